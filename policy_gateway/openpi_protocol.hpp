// openpi's request and response messages (PROTOCOLS.md §1), pure encode/decode, no I/O.
//
// Request:  {state_key: array, images_key: {name: uint8 array}, prompt_key: str}
//           (images_key empty: each image is a top-level key). Key names are configuration.
// Response: {"actions": (H, D) <f4 or <f8 array, "policy_timing": {"infer_ms": f},
//            "server_timing": {"infer_ms": f, "prev_total_ms": f}}; unknown keys ignored.
//
// Thread-safe. decode_response never throws: every malformed input gets its own reason,
// the name of a health counter.
#pragma once

#include <Eigen/Core>

#include <msgpack.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "policy_gateway/ndarray.hpp"

namespace egomi::gateway {

struct ObservationKeys {
  std::string state_key = "state";
  std::string images_key = "images";   // empty: images are top-level keys
  std::string prompt_key = "prompt";   // empty: no prompt sent
};

// A borrowed observation: arrays point at caller-owned bytes.
struct ObservationView {
  NdArrayView state;
  std::vector<std::pair<std::string, NdArrayView>> images;
  std::string prompt;
};

// Encodes into `out` (cleared first; reuse it to avoid reallocation).
void encode_observation(const ObservationKeys& keys, const ObservationView& obs,
                        msgpack::sbuffer& out);

using ActionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

enum class ResponseError {
  kNone,
  kTruncated,         // msgpack ended early
  kMalformed,         // bytes are not msgpack (or exceed the decoder's limits)
  kNotAMap,           // top level is not a map
  kMissingActions,    // no "actions" key
  kStringKeys,        // "actions" is an array map with str keys instead of bin
  kNotAnArray,        // "actions" is not an array map, or lacks fields
  kWrongDtype,        // not <f4 / <f8
  kWrongShape,        // not 2-D, H < horizon or D != dim
  kDataSizeMismatch,  // data length does not match shape and dtype
  kNonFinite          // NaN or inf in the actions
};
std::string_view to_string(ResponseError error);
// Every reason other than kNone, for registering health counters up front.
const std::vector<ResponseError>& all_response_errors();

struct DecodedResponse {
  ResponseError error = ResponseError::kNone;
  std::string detail;                 // human-readable, e.g. "shape (39, 29), need H >= 40"
  ActionMatrix actions;               // H x D, valid when error == kNone
  DType dtype = DType::kFloat32;      // wire dtype of actions
  std::optional<double> policy_infer_ms;
  std::optional<double> server_infer_ms;
};

// Decodes a response frame; requires H >= min_horizon and D == dim.
DecodedResponse decode_response(const uint8_t* data, std::size_t size, int min_horizon, int dim);

// Decodes a msgpack map into a JSON-like text for logs and policy-check (the metadata frame).
// Arrays print as "ndarray(dtype, shape)". Returns std::nullopt on bytes that are not msgpack.
std::optional<std::string> msgpack_to_json(const uint8_t* data, std::size_t size);

// The unpack limits used for every frame from the network: bounded so that a hostile
// header cannot make the decoder allocate more than the frame could hold.
msgpack::unpack_limit network_unpack_limit(std::size_t frame_size);

}  // namespace egomi::gateway
