// Training of one ensemble member (LibTorch).
#include "uap_prediction/training.hpp"

#include "network_impl.hpp"
#include "uap_core/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace uap::prediction {

namespace fs = std::filesystem;

fs::path member_dir(const fs::path& model_dir, int member) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "member_%02d", member);
  return model_dir / buf;
}

bool member_finished(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "weights.pt", ec) && fs::is_regular_file(dir / "train.json", ec);
}

std::vector<std::size_t> member_indices(const ModelConfig& config, int member, std::size_t n) {
  std::vector<std::size_t> idx(n);
  if (config.ensemble.resample == Resample::bootstrap) {
    std::mt19937_64 rng(member_seed(config.training.seed, member) ^ 0xB0075724ULL);
    std::uniform_int_distribution<std::size_t> pick(0, n == 0 ? 0 : n - 1);
    for (auto& i : idx) i = pick(rng);
  } else {
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  }
  return idx;
}

namespace {

struct Phase {
  bool nll = false;
  int epochs = 0;
};

std::vector<Phase> phases_of(const ModelConfig& c) {
  const TrainingConfig& t = c.training;
  if (c.network.head == HeadKind::deterministic) return {{false, t.mse_epochs}};
  if (t.strategy == Strategy::spt || t.strategy == Strategy::elbo) return {{true, t.nll_epochs}};
  std::vector<Phase> p;
  if (t.mse_epochs > 0) p.push_back({false, t.mse_epochs});
  if (t.nll_epochs > 0) p.push_back({true, t.nll_epochs});
  return p;
}

// The loss of a batch: weighted (eq. 2.5 / eq. 3) or winner-takes-all (+ cross-entropy on the weights).
torch::Tensor batch_loss(const NetOutput& o, const Batch& b, bool nll, Strategy strategy) {
  const torch::Tensor per = masked_step_mean(nll ? nll_per_step(o, b.future) : se_per_step(o, b.future), b.mask);
  if (strategy == Strategy::wta && o.log_w.size(1) > 1) {
    torch::Tensor winner;
    {
      torch::NoGradGuard ng;
      winner = masked_step_mean(se_per_step(o, b.future).sqrt(), b.mask).argmin(1, true);
    }
    return (per.gather(1, winner) - o.log_w.gather(1, winner)).mean();
  }
  return (torch::exp(o.log_w) * per).sum(1).mean();
}

// The loss of a batch for the model's head: the ELBO (weight beta on its KL term) for a cvae.
torch::Tensor model_loss(WaleNet& net, const Batch& batch, bool nll, Strategy strategy, double beta, double alpha) {
  if (net->cfg.head == HeadKind::cvae) {
    const auto [o, log_q] = net->forward_cvae(batch);
    return elbo_terms(o, log_q, batch, beta, alpha).loss;
  }
  return batch_loss(net->forward(batch), batch, nll, strategy);
}

// Validation: the full bound (beta = 1) without the mutual-information term.
double mean_loss(WaleNet& net, const Dataset& d, bool nll, Strategy strategy, int batch_size) {
  torch::NoGradGuard ng;
  net->eval();
  std::vector<std::size_t> idx(d.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  double sum = 0.0;
  for (std::size_t b = 0; b < idx.size(); b += static_cast<std::size_t>(batch_size)) {
    const std::size_t e = std::min(idx.size(), b + static_cast<std::size_t>(batch_size));
    const Batch batch = make_batch(d, idx, b, e);
    sum += model_loss(net, batch, nll, strategy, 1.0, 0.0).item<double>() * static_cast<double>(e - b);
  }
  net->train();
  return idx.empty() ? 0.0 : sum / static_cast<double>(idx.size());
}

struct Checkpoint {
  int epochs_done = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<EpochRecord> records;
  double seconds = 0.0;
};

nlohmann::json records_json(const std::vector<EpochRecord>& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : r) a.push_back({{"phase", e.phase}, {"train_loss", e.train_loss}, {"val_loss", e.val_loss}, {"seconds", e.seconds}});
  return a;
}

void write_checkpoint(const fs::path& dir, const Checkpoint& c) {
  nlohmann::json j{{"epochs_done", c.epochs_done}, {"best", c.best}, {"seconds", c.seconds}, {"epochs", records_json(c.records)}};
  core::write_file_atomically(dir / "checkpoint.json", j.dump(1) + "\n");
}

bool read_checkpoint(const fs::path& dir, Checkpoint& c) {
  std::ifstream in(dir / "checkpoint.json");
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    c.epochs_done = j.at("epochs_done").get<int>();
    c.best = j.at("best").is_null() ? std::numeric_limits<double>::infinity() : j.at("best").get<double>();
    c.seconds = j.at("seconds").get<double>();
    for (const auto& e : j.at("epochs")) {
      c.records.push_back({e.at("phase").get<std::string>(), e.at("train_loss").get<double>(), e.at("val_loss").get<double>(),
                           e.at("seconds").get<double>()});
    }
  } catch (const std::exception& e) {
    throw std::runtime_error((dir / "checkpoint.json").string() + ": corrupt checkpoint (" + e.what() +
                             "); delete the member folder to retrain it");
  }
  return true;
}

}  // namespace

MemberResult train_member(const ModelConfig& config, int member, const Dataset& train, const Dataset& validation,
                          const fs::path& dir, const TrainProgressFn& progress) {
  MemberResult result;
  if (member_finished(dir)) {
    result.already_done = true;
    return result;
  }
  if (train.size() == 0) throw std::runtime_error("train_member: the training set is empty");
  if (validation.size() == 0) throw std::runtime_error("train_member: the validation set is empty");
  const std::string fp = config.network.features.fingerprint();
  if (train.features.fingerprint() != fp || validation.features.fingerprint() != fp) {
    throw std::runtime_error("train_member: the datasets' feature sizes differ from the network's");
  }
  fs::create_directories(dir);
  use_single_torch_thread();
  const std::uint64_t seed = member_seed(config.training.seed, member);
  PredictionNetwork network(config.network, seed);
  WaleNet& net = network.impl().net;
  const std::vector<std::size_t> base = member_indices(config, member, train.size());
  result.train_samples = base.size();
  const std::vector<Phase> phases = phases_of(config);
  int total_epochs = 0;
  for (const Phase& p : phases) total_epochs += p.epochs;
  const TrainingConfig& tc = config.training;
  const auto bs = static_cast<std::size_t>(tc.batch_size);
  const std::size_t batches = (base.size() + bs - 1) / bs;

  Checkpoint ck;
  const bool resumed = read_checkpoint(dir, ck);
  const fs::path ck_model = dir / "checkpoint_model.pt", ck_optim = dir / "checkpoint_optim.pt", best_file = dir / "best.pt";
  const auto make_optimizer = [&] {
    return std::make_unique<torch::optim::Adam>(net->parameters(), torch::optim::AdamOptions(tc.learning_rate));
  };
  std::unique_ptr<torch::optim::Adam> opt = make_optimizer();
  if (resumed && ck.epochs_done > 0) {
    try {
      torch::load(net, ck_model.string());
      torch::load(*opt, ck_optim.string());
    } catch (const c10::Error& e) {
      throw std::runtime_error(dir.string() + ": cannot resume from the checkpoint (" +
                               std::string(e.what_without_backtrace()).substr(0, 200) + "); delete the folder to retrain");
    }
  }
  const auto t_start = std::chrono::steady_clock::now();
  double last_val = std::numeric_limits<double>::quiet_NaN();
  if (!ck.records.empty()) last_val = ck.records.back().val_loss;
  int epoch = 0;
  for (std::size_t pi = 0; pi < phases.size(); ++pi) {
    const Phase& ph = phases[pi];
    const int phase_begin = epoch;
    for (int pe = 0; pe < ph.epochs; ++pe, ++epoch) {
      if (epoch < ck.epochs_done) continue;  // done before the interruption
      if (pe == 0 && pi > 0) {
        // Phase 2 starts from the best phase-1 checkpoint, with a fresh optimizer.
        torch::load(net, best_file.string());
        opt = make_optimizer();
        ck.best = std::numeric_limits<double>::infinity();
      }
      (void)phase_begin;
      const auto t_epoch = std::chrono::steady_clock::now();
      std::vector<std::size_t> order = base;
      std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(epoch) + 17ULL);
      std::shuffle(order.begin(), order.end(), rng);
      net->train();
      double sum = 0.0;
      std::size_t seen = 0;
      for (std::size_t bi = 0; bi < batches; ++bi) {
        const std::size_t b = bi * bs, e = std::min(order.size(), b + bs);
        const Batch batch = make_batch(train, order, b, e);
        opt->zero_grad();
        // elbo: the KL weight rises linearly from 0 to 1 over the first kl_anneal_epochs epochs, by batch.
        const double beta = std::min(1.0, (static_cast<double>(epoch) + static_cast<double>(bi) / static_cast<double>(batches)) /
                                              static_cast<double>(tc.kl_anneal_epochs));
        const torch::Tensor loss = model_loss(net, batch, ph.nll, tc.strategy, beta, tc.mutual_information_weight);
        const double lv = loss.item<double>();
        if (!std::isfinite(lv)) {
          throw std::runtime_error(dir.string() + ": the training loss became non-finite in epoch " + std::to_string(epoch + 1) +
                                   " (lower training.learning_rate)");
        }
        loss.backward();
        torch::nn::utils::clip_grad_norm_(net->parameters(), tc.grad_clip_norm);
        opt->step();
        sum += lv * static_cast<double>(e - b);
        seen += e - b;
        if (progress) {
          progress({member, epoch, total_epochs, bi + 1, batches, sum / static_cast<double>(seen), last_val, ph.nll ? "nll" : "mse"});
        }
      }
      const double val = mean_loss(net, validation, ph.nll, tc.strategy, tc.batch_size);
      last_val = val;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_epoch).count();
      ck.records.push_back({ph.nll ? "nll" : "mse", sum / static_cast<double>(seen), val, secs});
      if (val < ck.best || !fs::exists(best_file)) {
        ck.best = val;
        core::write_file_atomically(best_file, [&net](const fs::path& tmp) { torch::save(net, tmp.string()); });
      }
      core::write_file_atomically(ck_model, [&net](const fs::path& tmp) { torch::save(net, tmp.string()); });
      core::write_file_atomically(ck_optim, [&opt](const fs::path& tmp) { torch::save(*opt, tmp.string()); });
      ck.epochs_done = epoch + 1;
      ck.seconds += secs;
      write_checkpoint(dir, ck);
    }
  }
  // The member is its best checkpoint of the last phase.
  torch::load(net, best_file.string());
  network.save(dir / "weights.pt");
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  result.epochs = ck.records;
  result.best_val_loss = ck.best;
  nlohmann::json j{{"member", member},
                   {"seed", seed},
                   {"resample", config.ensemble.resample == Resample::bootstrap ? "bootstrap" : "shuffle"},
                   {"train_samples", base.size()},
                   {"validation_samples", validation.size()},
                   {"parameters", network.parameter_count()},
                   {"best_val_loss", ck.best},
                   {"train_seconds", ck.seconds},
                   {"resumed", resumed},
                   {"epochs", records_json(ck.records)}};
  core::write_file_atomically(dir / "train.json", j.dump(1) + "\n");
  std::error_code ec;
  fs::remove(ck_model, ec);
  fs::remove(ck_optim, ec);
  fs::remove(best_file, ec);
  fs::remove(dir / "checkpoint.json", ec);
  return result;
}

double evaluate_loss(const ModelConfig& config, const fs::path& weights, const Dataset& data, bool nll_phase) {
  PredictionNetwork n = PredictionNetwork::load(weights, config.network);
  return mean_loss(n.impl().net, data, nll_phase, config.training.strategy, config.training.batch_size);
}

}  // namespace uap::prediction
