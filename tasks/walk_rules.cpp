#include "tasks/walk_rules.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace ihu::tasks {
namespace {

bool down(double contact) { return contact > 0.5; }

std::string range_text(double lo, double hi) {
  std::ostringstream s;
  s << "(" << lo << ", " << hi << ")";
  return s.str();
}

}  // namespace

WalkRules::WalkRules(WalkRuleSpec spec, std::vector<std::string> names, unsigned enabled)
    : spec_(std::move(spec)), names_(std::move(names)), enabled_(enabled & kAllWalkRules) {
  paws_ = spec_.front_paws;
  paws_.insert(paws_.end(), spec_.back_paws.begin(), spec_.back_paws.end());
}

bool WalkRules::is_front(int device) const {
  return std::find(spec_.front_paws.begin(), spec_.front_paws.end(), device) != spec_.front_paws.end();
}

void WalkRules::fail(int rule, uint32_t tick, const std::string& reason, int device) {
  if (!broken_) broken_ = RuleBreak{rule, tick, "tick " + std::to_string(tick) + ": " + reason, device};
}

int WalkRules::steps(int device) const {
  const auto i = static_cast<std::size_t>(device);
  return device >= 0 && i < steps_.size() ? steps_[i] : 0;
}

double WalkRules::broken_share(int rule) const {
  if (rule < 1 || rule > 4 || !on(rule)) return 0.0;
  if (rule == 4) return front_lifts_ > 0 ? static_cast<double>(front_lifts_out_of_turn_) / front_lifts_ : 0.0;
  const uint32_t judged = rule == 3 ? settled_ticks_ : ticks_;
  return judged > 0 ? static_cast<double>(broken_ticks_[rule - 1]) / judged : 0.0;
}

double WalkRules::fault_share(int device) const {
  const auto i = static_cast<std::size_t>(device);
  return device >= 0 && i < fault_ticks_.size() && ticks_ > 0 ? static_cast<double>(fault_ticks_[i]) / ticks_ : 0.0;
}

void WalkRules::observe(uint32_t tick, const std::vector<double>& r) {
  if (fault_ticks_.size() < r.size()) fault_ticks_.resize(r.size(), 0);
  ++ticks_;
  const auto angle_rule = [&](int rule, const std::vector<int>& joints, double lo, double hi) {
    if (!on(rule)) return;
    bool broken_now = false;
    for (int j : joints) {
      const double a = r[static_cast<std::size_t>(j)];
      if (!(a > lo && a < hi)) {
        ++fault_ticks_[static_cast<std::size_t>(j)];
        if (!broken_now) {
          std::ostringstream s;
          s << names_[static_cast<std::size_t>(j)] << " at " << std::fixed << std::setprecision(4) << a
            << " rad, outside " << range_text(lo, hi);
          fail(rule, tick, s.str(), j);
        }
        broken_now = true;
      }
    }
    if (broken_now) ++broken_ticks_[rule - 1];
  };
  angle_rule(1, spec_.j1, spec_.j1_min, spec_.j1_max);
  angle_rule(2, spec_.j3, spec_.j3_min, spec_.j3_max);

  // the paws' debounced states; a lift is a paw going from down to up
  const bool first = paw_down_.empty();
  if (first) {
    paw_down_.assign(r.size(), -1);
    disagree_.assign(r.size(), 0);
    lifted_settled_.assign(r.size(), 0);
    steps_.assign(r.size(), 0);
  }
  std::vector<int> lifted;
  for (int p : paws_) {
    const auto i = static_cast<std::size_t>(p);
    const int reading = down(r[i]) ? 1 : 0;
    if (first) {
      paw_down_[i] = reading;
      continue;
    }
    disagree_[i] = reading == paw_down_[i] ? 0 : disagree_[i] + 1;
    if (disagree_[i] < std::max(1, spec_.paw_debounce_ticks)) continue;
    disagree_[i] = 0;
    paw_down_[i] = reading;
    if (reading == 0) {
      lifted.push_back(p);
      lifted_settled_[i] = tick >= spec_.settle_ticks;
    } else if (lifted_settled_[i]) {
      ++steps_[i];
      lifted_settled_[i] = 0;
    }
  }

  if (on(3) && tick >= spec_.settle_ticks) {
    ++settled_ticks_;
    int n = 0;
    for (int p : paws_) n += paw_down_[static_cast<std::size_t>(p)];
    if (n < spec_.min_paws_down) {
      ++broken_ticks_[2];
      for (int p : paws_) {
        if (!paw_down_[static_cast<std::size_t>(p)]) ++fault_ticks_[static_cast<std::size_t>(p)];
      }
      // the blame: the paw that lifted last (this tick's first lift, else the earliest up)
      int culprit = lifted.empty() ? -1 : lifted.front();
      for (std::size_t k = 0; k < paws_.size() && culprit < 0; ++k)
        if (!paw_down_[static_cast<std::size_t>(paws_[k])]) culprit = paws_[k];
      fail(3, tick, std::to_string(n) + " paws down, fewer than " + std::to_string(spec_.min_paws_down), culprit);
    }
  }

  // within one tick the front paws' lifts come first, so a back paw lifting in the same tick
  // follows them
  for (int p : lifted) {
    lifts_.push_back(p);
    lift_ticks_.push_back(tick);
    if (!is_front(p)) {
      waiting_front_ = -1;
      continue;
    }
    if (on(4)) ++front_lifts_;
    if (waiting_front_ >= 0 && on(4)) {
      ++front_lifts_out_of_turn_;
      fail(4, tick,
           names_[static_cast<std::size_t>(p)] + " lifted after " +
               names_[static_cast<std::size_t>(waiting_front_)] +
               " with no back paw lifting in between",
           p);
    }
    waiting_front_ = p;
  }
}

}  // namespace ihu::tasks
