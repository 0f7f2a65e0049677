// libFuzzer target of the response decoder: any bytes must give either a valid chunk or a
// named reason, never a crash, a hang or an unbounded allocation (built with clang,
// -fsanitize=fuzzer,address,undefined; run 60 s by ctest, label fuzz).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "policy_gateway/openpi_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using egomi::gateway::ResponseError;
  const egomi::gateway::DecodedResponse r = egomi::gateway::decode_response(data, size, 1, 29);
  if (r.error == ResponseError::kNone) {
    if (r.actions.cols() != 29 || r.actions.rows() < 1 || !r.actions.allFinite()) std::abort();
  } else if (r.detail.empty()) {
    std::abort();
  }
  (void)egomi::gateway::msgpack_to_json(data, size);
  return 0;
}
