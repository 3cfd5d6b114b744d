#include "evolver_node/checkpoint.hpp"

#include <cstring>

#include "evolver_node/optimizer/cmaes.hpp"
#include "evolver_node/optimizer/cmaes_per_network.hpp"
#include "evolver_node/optimizer/cosyne.hpp"
#include "evolver_node/optimizer/esp_optimizer.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"

namespace ihu::evolver {
namespace {

constexpr char kMagic[8] = {'I', 'H', 'U', 'C', 'K', 'P', 'T', '1'};
constexpr std::size_t kHeader = 24;

uint64_t fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint64_t get_u64(const std::string& in, std::size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)])) << (8 * i);
  return v;
}

std::vector<double> genes(const schema::Neuron& n) { return {n.gene().begin(), n.gene().end()}; }

void set_genes(schema::Neuron& n, const std::vector<double>& g) {
  n.mutable_gene()->Assign(g.begin(), g.end());
}

}  // namespace

void write_checkpoint(const std::filesystem::path& run_dir, const schema::Checkpoint& checkpoint) {
  std::string payload;
  if (!checkpoint.SerializeToString(&payload)) throw std::runtime_error("checkpoint: cannot be serialised");
  std::string bytes(kMagic, sizeof kMagic);
  put_u64(bytes, payload.size());
  put_u64(bytes, fnv1a64(payload));
  bytes += payload;
  const auto current = run_dir / kCheckpointFile;
  const auto tmp = run_dir / (std::string(kCheckpointFile) + ".next");
  write_file_atomically(tmp, bytes);  // complete and synced before anything is renamed
  // checkpoint.pb exists at every moment: the old one is hard-linked to become the previous
  // one, then the new one renamed over it (each rename atomic)
  if (std::filesystem::exists(current)) {
    const auto link = run_dir / (std::string(kPreviousCheckpointFile) + ".next");
    std::filesystem::remove(link);
    std::filesystem::create_hard_link(current, link);
    std::filesystem::rename(link, run_dir / kPreviousCheckpointFile);
  }
  std::filesystem::rename(tmp, current);
}

schema::Checkpoint read_checkpoint(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw InputError(file.string(), "checkpoint", "no such file", file.string());
  const std::string bytes = read_file(file);
  const std::string size = std::to_string(bytes.size()) + " bytes";
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw InputError(file.string(), "checkpoint", "not an IHU checkpoint (bad header)", size);
  }
  const uint64_t length = get_u64(bytes, 8);
  if (length != bytes.size() - kHeader) {
    throw InputError(file.string(), "checkpoint", "truncated: header promises " + std::to_string(length) +
                     " payload bytes", size);
  }
  const std::string payload = bytes.substr(kHeader);
  if (fnv1a64(payload) != get_u64(bytes, 16)) {
    throw InputError(file.string(), "checkpoint", "corrupt: payload checksum mismatch", size);
  }
  schema::Checkpoint checkpoint;
  if (!checkpoint.ParseFromString(payload)) {
    throw InputError(file.string(), "checkpoint", "payload does not parse", size);
  }
  return checkpoint;
}

void store_esp_state(const esp::EspState& s, schema::Checkpoint& c) {
  c.set_generation(s.generation);
  c.clear_rng_state();
  for (uint64_t w : s.rng_before_draw) c.add_rng_state(w);
  c.clear_subpopulation();
  for (const auto& sub : s.population) {
    schema::Subpopulation* out = c.add_subpopulation();
    for (const auto& n : sub) set_genes(*out->add_neuron(), n);
  }
  c.set_has_best(s.has_best);
  c.set_best_fitness(s.best_fitness);
  c.set_last_improvement(s.last_improvement);
  c.clear_best_neuron();
  for (const auto& n : s.best_neurons) set_genes(*c.add_best_neuron(), n);
  c.clear_best_network();
  for (const auto& n : s.best_networks) set_genes(*c.add_best_network(), n);
  c.mutable_hidden()->Assign(s.hidden.begin(), s.hidden.end());
  c.mutable_best_hidden()->Assign(s.best_hidden.begin(), s.best_hidden.end());
  c.set_has_burst(s.has_burst);
  c.set_burst_best(s.burst_best);
  c.set_lesion_next(s.lesion_next);
  c.mutable_performance_queue()->Assign(s.performance_queue.begin(), s.performance_queue.end());
  // esp.phases only: a run without phases keeps the checkpoint it always had
  c.clear_phase_neuron();
  c.clear_centre_neuron();
  if (s.phase_has_best || s.phase_gain || s.has_centre || !s.phase_neurons.empty()) {
    c.set_phase_has_best(s.phase_has_best);
    c.set_phase_best_fitness(s.phase_best_fitness);
    c.set_phase_gain(s.phase_gain);
    c.set_has_centre(s.has_centre);
    for (const auto& n : s.phase_neurons) set_genes(*c.add_phase_neuron(), n);
    for (const auto& n : s.centre_neurons) set_genes(*c.add_centre_neuron(), n);
  }
}

esp::EspState load_esp_state(const schema::Checkpoint& c) {
  esp::EspState s;
  s.generation = c.generation();
  if (c.rng_state_size() != 4) {
    throw std::invalid_argument("checkpoint holds " + std::to_string(c.rng_state_size()) +
                                " RNG words, expected 4");
  }
  for (int i = 0; i < 4; ++i) s.rng_before_draw[static_cast<std::size_t>(i)] = c.rng_state(i);
  for (const auto& sub : c.subpopulation()) {
    auto& out = s.population.emplace_back();
    for (const auto& n : sub.neuron()) out.push_back(genes(n));
  }
  s.has_best = c.has_best();
  s.best_fitness = c.best_fitness();
  s.last_improvement = c.last_improvement();
  for (const auto& n : c.best_neuron()) s.best_neurons.push_back(genes(n));
  for (const auto& n : c.best_network()) s.best_networks.push_back(genes(n));
  s.hidden.assign(c.hidden().begin(), c.hidden().end());
  s.best_hidden.assign(c.best_hidden().begin(), c.best_hidden().end());
  s.has_burst = c.has_burst();
  s.burst_best = c.burst_best();
  s.lesion_next = c.lesion_next();
  s.performance_queue.assign(c.performance_queue().begin(), c.performance_queue().end());
  s.phase_has_best = c.phase_has_best();
  s.phase_best_fitness = c.phase_best_fitness();
  s.phase_gain = c.phase_gain();
  s.has_centre = c.has_centre();
  for (const auto& n : c.phase_neuron()) s.phase_neurons.push_back(genes(n));
  for (const auto& n : c.centre_neuron()) s.centre_neurons.push_back(genes(n));
  return s;
}

namespace {

std::array<uint64_t, 4> rng_words(const schema::Checkpoint& c) {
  if (c.rng_state_size() != 4) {
    throw std::invalid_argument("checkpoint holds " + std::to_string(c.rng_state_size()) + " RNG words, expected 4");
  }
  return {c.rng_state(0), c.rng_state(1), c.rng_state(2), c.rng_state(3)};
}

void set_rng_words(schema::Checkpoint& c, const std::array<uint64_t, 4>& words) {
  c.clear_rng_state();
  for (uint64_t w : words) c.add_rng_state(w);
}


void store_cmaes(const optimizer::CmaesState& s, schema::CmaesCheckpoint& out) {
  out.Clear();
  out.set_lambda(s.lambda);
  out.set_restarts(s.restarts);
  out.set_since_restart(s.since_restart);
  out.set_eigen_generation(s.eigen_generation);
  out.mutable_mean()->Assign(s.mean.begin(), s.mean.end());
  out.mutable_p_sigma()->Assign(s.p_sigma.begin(), s.p_sigma.end());
  out.mutable_p_c()->Assign(s.p_c.begin(), s.p_c.end());
  out.set_sigma(s.sigma);
  out.mutable_covariance()->Assign(s.covariance.begin(), s.covariance.end());
  out.mutable_basis()->Assign(s.basis.begin(), s.basis.end());
  out.mutable_scales()->Assign(s.scales.begin(), s.scales.end());
  out.mutable_recent_best()->Assign(s.recent_best.begin(), s.recent_best.end());
  out.set_has_best(s.has_best);
  out.set_best_fitness(s.best_fitness);
  out.mutable_best_society()->Assign(s.best.begin(), s.best.end());
  out.set_last_improvement(s.last_improvement);
  out.set_restart_best(s.restart_best);
  out.set_restart_best_age(s.restart_best_age);
}

// everything but the generation and the random state, which the caller sets
optimizer::CmaesState load_cmaes(const schema::CmaesCheckpoint& in) {
  optimizer::CmaesState s;
  s.lambda = in.lambda();
  s.restarts = in.restarts();
  s.since_restart = in.since_restart();
  s.eigen_generation = in.eigen_generation();
  s.mean.assign(in.mean().begin(), in.mean().end());
  s.p_sigma.assign(in.p_sigma().begin(), in.p_sigma().end());
  s.p_c.assign(in.p_c().begin(), in.p_c().end());
  s.sigma = in.sigma();
  s.covariance.assign(in.covariance().begin(), in.covariance().end());
  s.basis.assign(in.basis().begin(), in.basis().end());
  s.scales.assign(in.scales().begin(), in.scales().end());
  s.recent_best.assign(in.recent_best().begin(), in.recent_best().end());
  s.has_best = in.has_best();
  s.best_fitness = in.best_fitness();
  s.best.assign(in.best_society().begin(), in.best_society().end());
  s.last_improvement = in.last_improvement();
  s.restart_best = in.restart_best();
  s.restart_best_age = in.restart_best_age();
  return s;
}

}  // namespace


void store_optimizer_state(const optimizer::Optimizer& o, schema::Checkpoint& c) {
  if (const auto* e = dynamic_cast<const optimizer::EspOptimizer*>(&o)) {
    store_esp_state(e->esp().state(), c);
  } else if (const auto* cos = dynamic_cast<const optimizer::Cosyne*>(&o)) {
    const optimizer::CosyneState s = cos->state();
    c.set_generation(s.generation);
    set_rng_words(c, s.rng);
    schema::CosyneCheckpoint& out = *c.mutable_cosyne();
    out.Clear();
    for (const auto& row : s.rows) set_genes(*out.add_society(), row);
    out.set_has_best(s.has_best);
    out.set_best_fitness(s.best_fitness);
    if (s.has_best) set_genes(*out.mutable_best_society(), s.best);
    out.set_last_improvement(s.last_improvement);
  } else if (const auto* cma = dynamic_cast<const optimizer::Cmaes*>(&o)) {
    const optimizer::CmaesState s = cma->state();
    c.set_generation(s.generation);
    set_rng_words(c, s.rng_before_draw);
    store_cmaes(s, *c.mutable_cmaes());
  } else if (const auto* per = dynamic_cast<const optimizer::CmaesPerNetwork*>(&o)) {
    const optimizer::CmaesPerNetworkState s = per->state();
    c.set_generation(s.generation);
    c.clear_rng_state();
    schema::CmaesPerNetworkCheckpoint& out = *c.mutable_cmaes_per_network();
    out.Clear();
    for (const optimizer::CmaesState& part : s.parts) {
      store_cmaes(part, *out.add_part());
      for (uint64_t w : part.rng_before_draw) out.add_part_rng_state(w);
    }
    out.set_has_best(s.has_best);
    out.set_best_fitness(s.best_fitness);
    for (const auto& network : s.best_networks) set_genes(*out.add_best_network(), network);
  } else {
    throw std::logic_error("checkpoint: optimiser " + o.name() + " has no checkpoint form");
  }
}

void restore_optimizer_state(optimizer::Optimizer& o, const schema::Checkpoint& c) {
  const char* held = c.has_cosyne()              ? "cosyne"
                     : c.has_cmaes()             ? "cmaes"
                     : c.has_cmaes_per_network() ? "cmaes_per_network"
                                                 : "esp";
  if (o.name() != held) {
    throw std::invalid_argument(std::string("checkpoint holds the state of ") + held + ", the experiment runs " +
                                o.name());
  }
  if (auto* e = dynamic_cast<optimizer::EspOptimizer*>(&o)) {
    e->esp().restore(load_esp_state(c));
  } else if (auto* cos = dynamic_cast<optimizer::Cosyne*>(&o)) {
    optimizer::CosyneState s;
    s.generation = c.generation();
    s.rng = rng_words(c);
    for (const auto& row : c.cosyne().society()) s.rows.push_back(genes(row));
    s.has_best = c.cosyne().has_best();
    s.best_fitness = c.cosyne().best_fitness();
    s.best = genes(c.cosyne().best_society());
    s.last_improvement = c.cosyne().last_improvement();
    cos->restore(s);
  } else if (auto* cma = dynamic_cast<optimizer::Cmaes*>(&o)) {
    optimizer::CmaesState s = load_cmaes(c.cmaes());
    s.generation = c.generation();
    s.rng_before_draw = rng_words(c);
    cma->restore(s);
  } else if (auto* per = dynamic_cast<optimizer::CmaesPerNetwork*>(&o)) {
    const schema::CmaesPerNetworkCheckpoint& in = c.cmaes_per_network();
    if (in.part_rng_state_size() != 4 * in.part_size()) {
      throw std::invalid_argument("checkpoint holds " + std::to_string(in.part_rng_state_size()) + " RNG words for " +
                                  std::to_string(in.part_size()) + " CMA-ES instances, expected 4 each");
    }
    optimizer::CmaesPerNetworkState s;
    s.generation = c.generation();
    for (int p = 0; p < in.part_size(); ++p) {
      optimizer::CmaesState part = load_cmaes(in.part(p));
      part.generation = c.generation();
      for (int w = 0; w < 4; ++w) part.rng_before_draw[static_cast<std::size_t>(w)] = in.part_rng_state(4 * p + w);
      s.parts.push_back(std::move(part));
    }
    s.has_best = in.has_best();
    s.best_fitness = in.best_fitness();
    for (const auto& network : in.best_network()) s.best_networks.push_back(genes(network));
    per->restore(s);
  }
}

}  // namespace ihu::evolver
