// The policy_gateway service: see policy_gateway_service.hpp.
#include "policy_gateway/policy_gateway_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Prompt.h"
#include "egomi_msgs/Sparks.h"
#include "policy_gateway/backoff.hpp"
#include "policy_gateway/openpi_client.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"
#include "services/math/math_error.hpp"
#include "services/math/relative.hpp"

namespace egomi::gateway {
namespace {

egomi::msg::Rot6dLayout to_msg(math::Rot6dLayout layout) {
  return layout == math::Rot6dLayout::kColumns ? egomi::msg::ROT6D_COLUMNS : egomi::msg::ROT6D_ROWS;
}

// The rot6d_layout named in the server's metadata, if any (our replay server sends it).
std::optional<std::string> metadata_layout(const std::vector<uint8_t>& metadata) {
  try {
    std::size_t offset = 0;
    const auto h = msgpack::unpack(reinterpret_cast<const char*>(metadata.data()), metadata.size(),
                                   offset, nullptr, nullptr, network_unpack_limit(metadata.size()));
    const msgpack::object& o = h.get();
    if (o.type != msgpack::type::MAP) return std::nullopt;
    for (uint32_t i = 0; i < o.via.map.size; ++i) {
      const auto& kv = o.via.map.ptr[i];
      if (kv.key.type == msgpack::type::STR && kv.val.type == msgpack::type::STR &&
          std::string_view(kv.key.via.str.ptr, kv.key.via.str.size) == "rot6d_layout") {
        return std::string(kv.val.via.str.ptr, kv.val.via.str.size);
      }
    }
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

void PolicyGatewayService::configure(const config::Section& section) {
  config_ = read_gateway_config(section);
}

bool PolicyGatewayService::assemble(dds::Node& node, uint64_t& last_state_seq,
                                    math::EeVector& state_W, int64_t& state_stamp_ns,
                                    std::vector<std::vector<uint8_t>>& images) {
  {
    const std::lock_guard lock(state_.mutex);
    if (state_.seq == 0 || state_.seq == last_state_seq) return false;  // nothing new yet
    state_W = state_.ee_W;
    state_stamp_ns = state_.stamp_ns;
    last_state_seq = state_.seq;
  }
  const int64_t now_ns = realtime_ns();
  const auto too_old = [&](int64_t stamp_ns) {
    return ns_to_s(now_ns - stamp_ns) > config_.max_age_s;
  };
  if (too_old(state_stamp_ns)) {
    node.health().errors().count("stale_observation");
    return false;
  }
  std::size_t i = 0;
  const auto take = [&](ImageSlot& slot) {
    const std::lock_guard lock(slot.mutex);
    if (slot.stamp_ns == 0) {
      node.health().errors().count("missing_input");
      spdlog::debug("no frame yet for '{}': not sent", slot.key);
      return false;
    }
    if (std::abs(ns_to_s(slot.stamp_ns - state_stamp_ns)) > config_.max_skew_s) {
      node.health().errors().count("skewed_observation");
      spdlog::debug("image '{}' is {:.3f} s from the state: not sent", slot.key,
                    ns_to_s(slot.stamp_ns - state_stamp_ns));
      return false;
    }
    images[i++] = slot.bytes;
    return true;
  };
  for (auto& slot : cameras_) {
    if (!take(*slot)) return false;
  }
  for (auto& slot : keyframes_) {
    // Keyframes are past frames by design: only their presence is required.
    const std::lock_guard lock(slot->mutex);
    if (slot->stamp_ns == 0) {
      node.health().errors().count("missing_input");
      return false;
    }
    images[i++] = slot->bytes;
  }
  return true;
}

void PolicyGatewayService::inference_loop(dds::Node& node, ShutdownSignal& shutdown) {
  auto& health = node.health();
  auto& latency = health.add_loop("inference", 0.0, 0.0);
  auto& chunks_received = health.errors().counter("chunks_received");
  auto& reconnects = health.errors().counter("reconnects");
  auto& layout_mismatch = health.errors().counter("server_layout_mismatch");
  OpenpiClient client(config_.client);
  Backoff backoff(config_.backoff_initial_s, config_.backoff_max_s);
  bool ever_connected = false;
  std::string waiting_logged;  // the services last reported as not home, "" when home
  uint64_t last_state_seq = 0;
  int64_t last_send_mono_ns = 0;
  msgpack::sbuffer request;
  std::vector<std::vector<uint8_t>> images(cameras_.size() + keyframes_.size());
  std::vector<float> state_f32(static_cast<std::size_t>(math::kEeDim));
  const std::vector<int64_t> image_shape = cameras_.empty() && keyframes_.empty()
      ? std::vector<int64_t>{}
      : (cameras_.empty() ? keyframes_ : cameras_).front()->preprocessor->shape();
  while (!shutdown.requested()) {
    if (!client.connected()) {
      try {
        client.connect();
        if (ever_connected) reconnects.increment();
        ever_connected = true;
        const auto server_layout = metadata_layout(client.metadata());
        if (server_layout && *server_layout != math::to_string(config_.layout)) {
          layout_mismatch.increment();
          spdlog::error("server's rot6d_layout '{}' differs from ours '{}': not sending",
                        *server_layout, math::to_string(config_.layout));
          client.disconnect();
          shutdown.wait_for(config_.backoff_max_s);
          continue;
        }
        backoff.reset();
        spdlog::info("connected to {}; metadata {}", config_.client.url,
                     msgpack_to_json(client.metadata().data(), client.metadata().size())
                         .value_or("(not msgpack)"));
      } catch (const ClientError& e) {
        health.errors().count(to_string(e.kind()));
        const double wait_s = backoff.next_s();
        spdlog::warn("{}; retrying in {:.2f} s", e.what(), wait_s);
        shutdown.wait_for(wait_s);
        continue;
      }
    }
    if (config_.max_inference_rate_hz > 0.0) {
      const double left_s = 1.0 / config_.max_inference_rate_hz - ns_to_s(monotonic_ns() - last_send_mono_ns);
      if (left_s > 0.0 && shutdown.wait_for(left_s)) break;
    }
    const int64_t now_mono_ns = monotonic_ns();
    if (!readiness_->ready(now_mono_ns)) {
      const std::string waiting = readiness_->waiting_for(now_mono_ns);
      if (waiting != waiting_logged) {
        spdlog::info("not sending observations: waiting for {} to be home (ACTIVE on health)", waiting);
        health.set_message("waiting for " + waiting + " to be home");
        waiting_logged = waiting;
      }
      shutdown.wait_for(0.05);
      continue;
    }
    if (!waiting_logged.empty()) {
      spdlog::info("the robot is home: sending observations");
      health.set_message("");
      waiting_logged.clear();
    }
    math::EeVector state_W;
    int64_t state_stamp_ns = 0;
    if (!assemble(node, last_state_seq, state_W, state_stamp_ns, images)) {
      shutdown.wait_for(0.005);
      continue;
    }
    math::EeVector state_rel;
    try {
      state_rel = math::to_relative_input(state_W, config_.layout);
    } catch (const math::MathError& e) {
      health.errors().count("bad_state");
      spdlog::warn("state/ee rejected: {}", e.what());
      continue;
    }
    ObservationView obs;
    std::vector<double> state_f64(state_rel.data(), state_rel.data() + math::kEeDim);
    if (config_.state_float64) {
      obs.state = {DType::kFloat64, {math::kEeDim}, reinterpret_cast<const uint8_t*>(state_f64.data()), 8 * state_f64.size()};
    } else {
      for (int k = 0; k < math::kEeDim; ++k) state_f32[static_cast<std::size_t>(k)] = static_cast<float>(state_rel[k]);
      obs.state = {DType::kFloat32, {math::kEeDim}, reinterpret_cast<const uint8_t*>(state_f32.data()), 4 * state_f32.size()};
    }
    std::size_t i = 0;
    for (const auto* slots : {&cameras_, &keyframes_}) {
      for (const auto& slot : *slots) {
        obs.images.push_back({slot->key, {DType::kUint8, image_shape, images[i].data(), images[i].size()}});
        ++i;
      }
    }
    {
      const std::lock_guard lock(prompt_mutex_);
      obs.prompt = prompt_;
    }
    encode_observation(config_.keys, obs, request);
    last_send_mono_ns = monotonic_ns();
    std::vector<uint8_t> reply;
    try {
      reply = client.infer(request.data(), request.size());
    } catch (const ClientError& e) {
      health.errors().count(to_string(e.kind()));
      if (e.kind() == ClientErrorKind::kServerError) spdlog::error("{}", e.what());
      else spdlog::warn("{}", e.what());
      continue;  // disconnected: the next iteration reconnects and sends the freshest
    }
    const double rtt_s = ns_to_s(monotonic_ns() - last_send_mono_ns);
    const DecodedResponse decoded = decode_response(reply.data(), reply.size(), config_.horizon, config_.dim);
    if (decoded.error != ResponseError::kNone) {
      health.errors().count("rejected_" + std::string(to_string(decoded.error)));
      spdlog::warn("chunk rejected ({}): {}", to_string(decoded.error), decoded.detail);
      continue;
    }
    ActionChunk chunk;
    try {
      const math::EeChunk rel = decoded.actions;
      chunk.samples_W = math::unpack_ee_chunk(math::chunk_to_absolute(rel, state_W, config_.layout), config_.layout);
    } catch (const math::MathError& e) {
      health.errors().count("rejected_bad_rotation");
      spdlog::warn("chunk rejected (bad_rotation): {}", e.what());
      continue;
    }
    chunk.t0_ns = state_stamp_ns;
    chunk.observation_stamp_ns = state_stamp_ns;
    chunk.dt_ns = s_to_ns(config_.dt_s);
    {
      const std::lock_guard lock(ensembler_mutex_);
      ensembler_->add(std::move(chunk));
    }
    chunks_received.increment();
    latency.record(rtt_s);
  }
}

void PolicyGatewayService::control_loop(dds::Node& node, ShutdownSignal& shutdown) {
  auto target_writer = node.writer<egomi::msg::EeTarget>(std::string(dds::topics::kTargetEe), dds::QosProfile::kCommand);
  auto left_writer = node.writer<egomi::msg::GripperCommand>(dds::topics::gripper_command("left"), dds::QosProfile::kCommand);
  auto right_writer = node.writer<egomi::msg::GripperCommand>(dds::topics::gripper_command("right"), dds::QosProfile::kCommand);
  auto& loop = node.health().add_loop("control", config_.control_rate_hz, 1.0);
  auto& starved_ticks = node.health().errors().counter("starved_ticks");
  auto& hold_ticks = node.health().errors().counter("hold_ticks");
  auto& degenerate = node.health().errors().counter("ensemble_degenerate_mean");
  node.ready();
  const int64_t period_ns = s_to_ns(1.0 / config_.control_rate_hz);
  uint32_t seq = 0;
  uint64_t degenerate_seen = 0;
  int64_t tick_ns = (realtime_ns() / period_ns + 1) * period_ns;
  while (!shutdown.requested()) {
    const int64_t wait_ns = tick_ns - realtime_ns();
    if (wait_ns > 0 && shutdown.wait_for(ns_to_s(wait_ns))) break;
    const int64_t t0 = monotonic_ns();
    std::optional<math::EeSample> measured;
    {
      const std::lock_guard lock(state_.mutex);
      if (state_.seq != 0) {
        try {
          measured = math::unpack_ee(state_.ee_W, config_.layout);
        } catch (const math::MathError&) {
          measured.reset();  // a degenerate measured rotation: a hold keeps the last target
        }
      }
    }
    TickResult r;
    {
      const std::lock_guard lock(ensembler_mutex_);
      r = ensembler_->tick(tick_ns, measured);
      const uint64_t d = ensembler_->degenerate_means();
      if (d > degenerate_seen) degenerate.increment(d - degenerate_seen);
      degenerate_seen = d;
    }
    if (r.status == TickStatus::kStarved) starved_ticks.increment();
    if (r.status == TickStatus::kHold) hold_ticks.increment();
    if (r.status != TickStatus::kNoTarget) {
      egomi::msg::EeTarget msg;
      msg.stamp_ns(tick_ns);
      msg.observation_stamp_ns(r.observation_stamp_ns);
      msg.seq(seq);
      msg.layout(to_msg(config_.layout));
      msg.contributing_chunks(static_cast<uint16_t>(r.contributing_chunks));
      try {
        const math::EeVector v = math::pack_ee(r.target_W, config_.layout);
        std::memcpy(msg.ee().data(), v.data(), sizeof(double) * math::kEeDim);
        const auto twist = math::pack_twist(r.twist_W);
        std::copy(twist.begin(), twist.end(), msg.twist_W().begin());
        if (!target_writer->write(msg)) node.health().errors().count("write_failed");
        const auto grip = [&](auto& writer, double closure) {
          egomi::msg::GripperCommand g;
          g.stamp_ns(tick_ns);
          g.seq(seq);
          g.closure(static_cast<float>(std::clamp(closure, 0.0, 1.0)));
          g.speed(config_.gripper_speed);
          g.force(config_.gripper_force);
          g.reactivate(false);
          if (!writer->write(g)) node.health().errors().count("write_failed");
        };
        grip(left_writer, r.target_W.grip_left);
        grip(right_writer, r.target_W.grip_right);
        ++seq;
      } catch (const math::MathError&) {
        node.health().errors().count("non_finite_target");
      }
    }
    loop.record(ns_to_s(monotonic_ns() - t0));
    tick_ns += period_ns;
    const int64_t now_ns = realtime_ns();
    if (tick_ns < now_ns) tick_ns = (now_ns / period_ns + 1) * period_ns;  // skipped ticks are past
  }
}

int PolicyGatewayService::run(dds::Node& node, ShutdownSignal& shutdown) {
  ensembler_.emplace(config_.ensemble);
  readiness_.emplace(config_.wait_for_home, config_.health_timeout_s);
  auto health_reader = node.reader<egomi::msg::Health>(
      std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
      [this](const egomi::msg::Health& h, const dds::SampleMeta&) {
        readiness_->update(h.service().to_string(), h.state() == egomi::msg::LIFECYCLE_ACTIVE, monotonic_ns());
      });
  prompt_ = config_.prompt;
  const auto make_slot = [&](const std::string& key) {
    auto slot = std::make_unique<ImageSlot>();
    slot->key = key;
    slot->preprocessor.emplace(config_.image_width_px, config_.image_height_px, config_.image_layout);
    return slot;
  };
  const std::pair<std::string, std::string_view> cams[] = {
      {config_.head_key, dds::topics::kCameraHead},
      {config_.wrist_left_key, dds::topics::kCameraWristLeft},
      {config_.wrist_right_key, dds::topics::kCameraWristRight}};
  std::unique_ptr<dds::Reader<egomi::msg::ImageHd>> head_reader;
  std::vector<std::unique_ptr<dds::Reader<egomi::msg::ImageVga>>> wrist_readers;
  auto& bad_image = node.health().errors().counter("bad_image");
  const auto on_image = [&bad_image](ImageSlot* slot) {
    return [slot, &bad_image](const auto& img, const dds::SampleMeta&) {
      const std::lock_guard lock(slot->mutex);
      try {
        slot->preprocessor->process(img.data().data(), img.width_px(), img.height_px(), img.step_bytes(),
                                    img.encoding(), img.data().size(), slot->bytes);
        slot->stamp_ns = img.stamp_ns();
      } catch (const std::invalid_argument& e) {
        bad_image.increment();
        spdlog::warn("{}: {}", slot->key, e.what());
      }
    };
  };
  for (const auto& [key, topic] : cams) {
    if (key.empty()) continue;
    cameras_.push_back(make_slot(key));
    ImageSlot* slot = cameras_.back().get();
    if (topic == dds::topics::kCameraHead) {
      head_reader = node.reader<egomi::msg::ImageHd>(std::string(topic), dds::QosProfile::kImage, on_image(slot));
    } else {
      wrist_readers.push_back(node.reader<egomi::msg::ImageVga>(std::string(topic), dds::QosProfile::kImage, on_image(slot)));
    }
  }
  for (const std::string& key : config_.keyframe_keys) keyframes_.push_back(make_slot(key));
  std::unique_ptr<dds::Reader<egomi::msg::KeyframeSet>> keyframe_reader;
  if (!keyframes_.empty()) {
    keyframe_reader = node.reader<egomi::msg::KeyframeSet>(
        std::string(dds::topics::kSparksKeyframes), dds::QosProfile::kImage,
        [this, &bad_image](const egomi::msg::KeyframeSet& set, const dds::SampleMeta&) {
          const std::size_t count = std::min<std::size_t>(set.count(), set.frames().size());
          const std::size_t want = keyframes_.size();
          const std::size_t filled = std::min(count, want);
          for (std::size_t j = 0; j < want; ++j) {
            ImageSlot& slot = *keyframes_[j];
            const std::lock_guard lock(slot.mutex);
            if (j >= filled) {
              // Fewer keyframes than slots (a still head, the start of an episode): a black
              // image, as the training data's -1 slots (docs/sparks.md); the set was received.
              std::size_t bytes = 1;
              for (const int64_t d : slot.preprocessor->shape()) bytes *= static_cast<std::size_t>(d);
              slot.bytes.assign(bytes, 0);
              slot.stamp_ns = set.stamp_ns() != 0 ? set.stamp_ns() : 1;
              continue;
            }
            const auto& kf = set.frames()[count - filled + j];
            try {
              slot.preprocessor->process(kf.data().data(), kf.width_px(), kf.height_px(), kf.step_bytes(),
                                         kf.encoding(), kf.data().size(), slot.bytes);
              slot.stamp_ns = kf.stamp_ns();
            } catch (const std::invalid_argument&) {
              bad_image.increment();
            }
          }
        });
  }
  auto& layout_mismatch = node.health().errors().counter("state_layout_mismatch");
  auto& bad_state = node.health().errors().counter("bad_state");
  auto state_reader = node.reader<egomi::msg::EeState>(
      std::string(dds::topics::kStateEe), dds::QosProfile::kSensor,
      [this, &layout_mismatch, &bad_state](const egomi::msg::EeState& s, const dds::SampleMeta&) {
        if (s.layout() != to_msg(config_.layout)) {
          layout_mismatch.increment();
          return;
        }
        math::EeVector v;
        for (int k = 0; k < math::kEeDim; ++k) v[k] = s.ee()[static_cast<std::size_t>(k)];
        if (!v.allFinite()) {
          bad_state.increment();
          return;
        }
        const std::lock_guard lock(state_.mutex);
        state_.ee_W = v;
        state_.stamp_ns = s.stamp_ns();
        ++state_.seq;
      });
  // Latched: a prompt set before the gateway started is delivered on discovery.
  auto prompt_reader = node.reader<egomi::msg::Prompt>(
      std::string(dds::topics::kPrompt), dds::QosProfile::kLatched,
      [this](const egomi::msg::Prompt& p, const dds::SampleMeta&) {
        std::string text = p.text().to_string();
        const std::lock_guard lock(prompt_mutex_);
        if (text != prompt_) spdlog::info("prompt is now \"{}\" (policy/prompt seq {})", text, p.seq());
        prompt_ = std::move(text);
      });
  std::thread inference([&] {
    try {
      inference_loop(node, shutdown);
    } catch (const std::exception& e) {
      spdlog::critical("inference thread failed: {}", e.what());
      shutdown.request();
    }
  });
  try {
    control_loop(node, shutdown);
  } catch (const std::exception& e) {
    spdlog::critical("control loop failed: {}", e.what());
    shutdown.request();
  }
  inference.join();
  return 0;
}

}  // namespace egomi::gateway
