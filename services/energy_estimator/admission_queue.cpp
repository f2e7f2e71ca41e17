#include "admission_queue.hpp"

#include <algorithm>

namespace uavplan::estimator {

AdmissionQueue::Verdict AdmissionQueue::push(Entry entry) {
  if (size_ >= limits_.max_queued) return Verdict::queue_full;
  auto& mine = by_client_[entry.client];
  if (mine.size() >= limits_.max_per_client) {
    if (mine.empty()) by_client_.erase(entry.client);
    return Verdict::client_full;
  }
  entry.give_up = std::min(entry.give_up, entry.arrived + limits_.max_wait);
  mine.push_back(std::move(entry));
  ++size_;
  return Verdict::queued;
}

std::vector<const AdmissionQueue::Entry*> AdmissionQueue::in_order() const {
  // The turns as pop takes them: one ready entry of each client, starting
  // with the client after the last one served, round after round.
  std::vector<std::pair<std::deque<Entry>::const_iterator, std::deque<Entry>::const_iterator>> cursors;
  const auto first = by_client_.upper_bound(last_served_);
  for (auto it = first; it != by_client_.end(); ++it) cursors.emplace_back(it->second.begin(), it->second.end());
  for (auto it = by_client_.begin(); it != first; ++it) cursors.emplace_back(it->second.begin(), it->second.end());
  std::vector<const Entry*> order;
  for (bool more = true; more;) {
    more = false;
    for (auto& [at, end] : cursors) {
      while (at != end && !at->ready) ++at;
      if (at == end) continue;
      order.push_back(&*at++);
      more = true;
    }
  }
  return order;
}

std::optional<AdmissionQueue::Entry> AdmissionQueue::pop(const std::function<bool(const Entry&)>& fits) {
  const auto order = in_order();
  if (order.empty() || !fits(*order.front())) return std::nullopt;
  const std::string client = order.front()->client;
  auto& mine = by_client_[client];
  const auto it = std::find_if(mine.begin(), mine.end(), [&](const Entry& e) { return &e == order.front(); });
  Entry taken = std::move(*it);
  mine.erase(it);
  if (mine.empty()) by_client_.erase(client);
  --size_;
  last_served_ = client;
  return taken;
}

std::vector<AdmissionQueue::Entry> AdmissionQueue::expire(Clock::time_point now) {
  std::vector<Entry> gone;
  for (auto c = by_client_.begin(); c != by_client_.end();) {
    auto& mine = c->second;
    for (auto it = mine.begin(); it != mine.end();) {
      if (it->give_up > now) {
        ++it;
        continue;
      }
      gone.push_back(std::move(*it));
      it = mine.erase(it);
      --size_;
    }
    c = mine.empty() ? by_client_.erase(c) : std::next(c);
  }
  return gone;
}

bool AdmissionQueue::remove(const std::string& id) {
  for (auto c = by_client_.begin(); c != by_client_.end(); ++c) {
    auto& mine = c->second;
    const auto it = std::find_if(mine.begin(), mine.end(), [&](const Entry& e) { return e.id == id; });
    if (it == mine.end()) continue;
    mine.erase(it);
    --size_;
    if (mine.empty()) by_client_.erase(c);
    return true;
  }
  return false;
}

void AdmissionQueue::set_ready(const std::string& id, bool ready) {
  for (auto& [client, mine] : by_client_)
    for (auto& e : mine)
      if (e.id == id) e.ready = ready;
}

std::size_t AdmissionQueue::position(const std::string& id) const {
  const auto order = in_order();
  for (std::size_t i = 0; i < order.size(); ++i)
    if (order[i]->id == id) return i + 1;
  return 0;
}

std::size_t AdmissionQueue::queued_by(const std::string& client) const {
  const auto it = by_client_.find(client);
  return it == by_client_.end() ? 0 : it->second.size();
}

}  // namespace uavplan::estimator
