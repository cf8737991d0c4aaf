#include "simulated_source.h"

#include "core/sim/capture_source.h"

namespace axis {

bool SimulatedSource::open(const SimulatorConfig& config, std::string* error) {
    if (!sim_.open(config, error)) {
        return false;
    }
    commands_.configure(config.commands, &sim_, CaptureTransport::Simulated);
    requests_.reset();
    capture_ = config.source == SimSource::Capture;
    return true;
}

bool SimulatedSource::next(SourceChunk& chunk) {
    if (!sim_.next(*batch_)) {
        return false;
    }
    chunk.due_ns = batch_->due_ns;
    chunk.data = batch_->bytes.data();
    chunk.size = batch_->bytes.size();
    chunk.source_ipv4 = batch_->source_ipv4;
    chunk.source_port = batch_->source_port;
    return true;
}

void SimulatedSource::streamed(const SourceChunk& chunk, int64_t now_ns) {
    commands_.on_stream(chunk.data, chunk.size, now_ns);
}

void SimulatedSource::request(const uint8_t* data, size_t size, int64_t now_ns) {
    requests_.feed(data, size);
    std::string_view json;
    while (requests_.next(json)) {
        commands_.handle(json, now_ns);
    }
}

bool SimulatedSource::replies(int64_t now_ns, std::vector<uint8_t>& out) {
    return commands_.take(now_ns, out);
}

int64_t SimulatedSource::next_reply_ns() const {
    return commands_.next_due_ns();
}

void SimulatedSource::close() {
    commands_.close();
}

std::string SimulatedSource::summary() const {
    return capture_ ? damage_summary(sim_.capture_stats()) : std::string();
}

FrameSourceFactory simulated_source(const SimulatorConfig& config) {
    return [config](std::string* error) -> std::unique_ptr<FrameSource> {
        auto source = std::make_unique<SimulatedSource>();
        if (!source->open(config, error)) {
            return nullptr;
        }
        return source;
    };
}

} // namespace axis
