#include "support/remote_replies.h"

#include "core/remote/json.h"
#include "core/remote/remote_message.h"

#include <doctest/doctest.h>

namespace axis::test {

std::string command(std::string_view name, uint32_t index, const std::string& extra) {
    std::string j = "{\"Type\":\"Command\",\"Command\":";
    json_append_string(j, name);
    j += ",\"Index\":" + std::to_string(index) + ",\"TimeStamp\":0" + extra + "}";
    return j;
}

std::vector<RemoteReply> parse_replies(const std::vector<uint8_t>& bytes) {
    std::vector<RemoteReply> got;
    RemoteMessageReader reader;
    reader.feed(bytes.data(), bytes.size());
    std::string_view json;
    while (reader.next(json)) {
        RemoteReply r;
        REQUIRE(parse_remote_message(json, r));
        got.push_back(r);
    }
    return got;
}

} // namespace axis::test
