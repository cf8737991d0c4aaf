#include "core/io/csv_writer.h"
#include "core/protocol/encoder.h"
#include "core/sim/simulator.h"

#include <cstdio>
#include <cstdlib>
#include <doctest/doctest.h>
#include <string>
#include <vector>

using namespace axis;

namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                cell += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                cell += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.push_back(cell);
            cell.clear();
        } else {
            cell += c;
        }
    }
    out.push_back(cell);
    return out;
}

std::vector<std::string> lines_of(std::FILE* f) {
    std::fflush(f);
    std::rewind(f);
    std::vector<std::string> out;
    std::string line;
    int c;
    while ((c = std::fgetc(f)) != EOF) {
        if (c == '\n') {
            out.push_back(line);
            line.clear();
        } else {
            line += char(c);
        }
    }
    return out;
}

} // namespace

TEST_CASE("csv: Calc frames get Axis Studio column names and every value round-trips") {
    SimulatorConfig c;
    c.kind = SimPacketKind::Calc;
    c.avatar_names = {"name, with \"comma\""};
    Simulator sim;
    REQUIRE(sim.open(c));
    CalcFrame f0, f1;
    sim.calc_frame(0, 10, f0);
    sim.calc_frame(0, 11, f1);
    f1.parts[3].lost = 1;
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    CsvWriter w(f);
    REQUIRE(w.write(0.5, f0));
    REQUIRE(w.write(0.75, f1));
    BvhFrame other;
    sim.bvh_frame(0, 1, other);
    CHECK_FALSE(w.write(1.0, other)); // another kind: skipped, counted
    CHECK(w.rows() == 2);
    CHECK(w.skipped() == 1);
    auto lines = lines_of(f);
    std::fclose(f);
    REQUIRE(lines.size() == 3);
    auto header = split(lines[0]);
    REQUIRE(header.size() == size_t(4 + 59 * 21));
    CHECK(header[0] == "Timestamp");
    CHECK(header[3] == "Frame-Index");
    const std::vector<std::string> hips = {"Hips-Sensor-Lost",   "Hips-Sensor-Quat-x", "Hips-Sensor-Quat-y",
                                           "Hips-Sensor-Quat-z", "Hips-Sensor-Quat-w", "Hips-Sensor-Gyro-x",
                                           "Hips-Sensor-Gyro-y", "Hips-Sensor-Gyro-z", "Hips-Sensor-Acce-x",
                                           "Hips-Sensor-Acce-y", "Hips-Sensor-Acce-z", "Hips-Joint-Velo-x",
                                           "Hips-Joint-Velo-y",  "Hips-Joint-Velo-z",  "Hips-Joint-Posi-x",
                                           "Hips-Joint-Posi-y",  "Hips-Joint-Posi-z",  "Hips-Bone-Quat-x",
                                           "Hips-Bone-Quat-y",   "Hips-Bone-Quat-z",   "Hips-Bone-Quat-w"};
    for (size_t i = 0; i < hips.size(); ++i) {
        CHECK(header[4 + i] == hips[i]);
    }
    CHECK(header[4 + 21] == "RightUpLeg-Sensor-Lost");
    CHECK(header.back() == "LeftHandPinky3-Bone-Quat-w");

    auto row = split(lines[2]);
    REQUIRE(row.size() == header.size());
    CHECK(row[0] == "0.750000");
    CHECK(row[2] == "name, with \"comma\"");
    CHECK(std::stoul(row[3]) == f1.frame_index);
    CHECK(row[4 + 3 * 21] == "1"); // RightFoot lost
    for (int b = 0; b < 59; ++b) {
        const CalcBodyPart& p = f1.parts[size_t(b)];
        const float expected[] = {p.sensor_quat.x, p.sensor_quat.y, p.sensor_quat.z, p.sensor_quat.w,
                                  p.gyro.x,        p.gyro.y,        p.gyro.z,        p.accel.x,
                                  p.accel.y,       p.accel.z,       p.velocity.x,    p.velocity.y,
                                  p.velocity.z,    p.position.x,    p.position.y,    p.position.z,
                                  p.bone_quat.x,   p.bone_quat.y,   p.bone_quat.z,   p.bone_quat.w};
        for (int k = 0; k < 20; ++k) {
            REQUIRE(std::strtof(row[size_t(4 + 21 * b + 1 + k)].c_str(), nullptr) == expected[k]);
        }
    }
}

TEST_CASE("csv: BVH frames get one column per channel in wire order") {
    SimulatorConfig c;
    c.with_disp = false;
    c.with_ref = true;
    c.rotation_order = RotationOrder::ZXY;
    Simulator sim;
    REQUIRE(sim.open(c));
    BvhFrame b;
    sim.bvh_frame(0, 3, b);
    std::FILE* f = std::tmpfile();
    CsvWriter w(f, SkeletonKind::AxisStudio, RotationOrder::ZXY);
    REQUIRE(w.write(0.0, b));
    BvhFrame with_disp = b;
    with_disp.with_disp = true;
    with_disp.data_count = uint16_t(bvh_value_count(kBoneCount, true, true));
    CHECK_FALSE(w.write(0.1, with_disp)); // another layout
    auto lines = lines_of(f);
    std::fclose(f);
    REQUIRE(lines.size() == 2);
    auto header = split(lines[0]);
    REQUIRE(header.size() == size_t(4 + 186));
    CHECK(header[4] == "Reference-Xposition");
    CHECK(header[7] == "Reference-Zrotation");
    CHECK(header[10] == "Hips-Xposition");
    CHECK(header[13] == "Hips-Zrotation");
    CHECK(header[14] == "Hips-Xrotation");
    CHECK(header[15] == "Hips-Yrotation");
    CHECK(header[16] == "RightUpLeg-Zrotation");
    auto row = split(lines[1]);
    REQUIRE(row.size() == header.size());
    for (int i = 0; i < b.data_count; ++i) {
        REQUIRE(std::strtof(row[size_t(4 + i)].c_str(), nullptr) == b.values[size_t(i)]);
    }
}

TEST_CASE("csv: avatar names a spreadsheet would run as formulas are neutralised") {
    SimulatorConfig c;
    Simulator sim;
    REQUIRE(sim.open(c));
    BvhFrame b;
    sim.bvh_frame(0, 0, b);
    std::FILE* f = std::tmpfile();
    CsvWriter w(f);
    const std::vector<std::string> names = {"=1+1", "+SUM(A1)", "-2", "@cmd", "\tx", "=a,b", "ok-1", ""};
    for (const std::string& name : names) {
        b.avatar_name.assign(name);
        REQUIRE(w.write(0.0, b));
    }
    auto lines = lines_of(f);
    std::fclose(f);
    REQUIRE(lines.size() == 1 + names.size());
    std::vector<std::string> cells;
    for (size_t i = 1; i < lines.size(); ++i) {
        cells.push_back(split(lines[i])[2]);
    }
    CHECK(cells ==
          std::vector<std::string>{"'=1+1", "'+SUM(A1)", "'-2", "'@cmd", "'\tx", "'=a,b", "ok-1", ""});
}
