// Predictions shared by the runs of one scenario (see prediction_memo.hpp).
#include "uap_sim/prediction_memo.hpp"

#include <chrono>
#include <cstring>
#include <utility>

namespace uap::sim {

namespace {

template <typename T>
void append(std::string& out, const T& v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out.append(bytes, sizeof(T));
}

void append_state(std::string& out, const core::State& s) {
  // field by field: padding bytes would make equal inputs differ
  append(out, s.t_s);
  append(out, s.x);
  append(out, s.y);
  append(out, s.yaw);
  append(out, s.v);
  append(out, s.a);
  append(out, s.curvature);
}

}  // namespace

const PredictionMemo::Entry* PredictionMemo::find(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

const PredictionMemo::Entry& PredictionMemo::insert(const std::string& key, Entry entry) {
  return entries_.try_emplace(key, std::move(entry)).first->second;
}

void PredictionMemo::clear() { entries_.clear(); }

std::string predictor_identity(const MethodSpec& spec) {
  if (spec.predictor == "none") return {};
  std::string id = spec.predictor;
  for (const auto& [key, value] : spec.params) {  // std::map: a fixed order
    if (key == "planner_config" || key == "risk_config") continue;
    id += '\n';
    id += key;
    id += '=';
    id += value;
  }
  return id;
}

std::string prediction_key(std::string_view identity, const std::vector<core::ObservedObstacle>& observed,
                           double t0_s, int horizon_steps, double dt_s) {
  std::string key;
  std::size_t samples = 0;
  for (const auto& o : observed) samples += o.history.size();
  key.reserve(identity.size() + 32 + observed.size() * 40 + samples * (8 + 7 * sizeof(double)));
  append(key, identity.size());
  key.append(identity);
  append(key, t0_s);
  append(key, horizon_steps);
  append(key, dt_s);
  append(key, observed.size());
  for (const auto& o : observed) {
    append(key, o.id);
    append(key, static_cast<int>(o.type));
    append(key, o.length_m);
    append(key, o.width_m);
    append(key, o.history.size());
    for (const auto& h : o.history) {
      append(key, h.step);
      append(key, static_cast<char>(h.observed));
      if (h.observed) append_state(key, h.state);
    }
  }
  return key;
}

MemoizedPredictor::MemoizedPredictor(std::unique_ptr<core::Predictor> inner, std::string identity, PredictionMemo& memo)
    : inner_(std::move(inner)), identity_(std::move(identity)), memo_(&memo) {}

core::PredictionSet MemoizedPredictor::predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                               int horizon_steps, double dt_s) {
  const std::string key = prediction_key(identity_, observed, t0_s, horizon_steps, dt_s);
  if (const PredictionMemo::Entry* e = memo_->find(key)) {
    memo_->count(true);
    last_reused_ms_ = e->compute_ms;
    return e->prediction;
  }
  memo_->count(false);
  last_reused_ms_.reset();
  const auto t = std::chrono::steady_clock::now();
  core::PredictionSet p = inner_->predict(observed, t0_s, horizon_steps, dt_s);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  return memo_->insert(key, PredictionMemo::Entry{p, ms}).prediction;
}

}  // namespace uap::sim
