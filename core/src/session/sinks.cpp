// Sinks: the host's side of each sink (its thread, queue and counters) and the frames it gets.

#include <chrono>

#include "gridfuse/session/outputs.hpp"
#include "session_impl.hpp"

namespace gridfuse::detail {

SinkWorker::SinkWorker(Instance<Sink> inst, int queue, SinkConfig::WhenFull when_full)
    : inst_(std::move(inst)),
      capacity_(static_cast<std::size_t>(std::max(queue, 1))),
      when_full_(when_full) {}

SinkWorker::~SinkWorker() {
  {
    const std::lock_guard lock(mutex_);
    closing_ = true;
    dropped_ += queue_.size();
    queue_.clear();
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  try {
    inst_.call("stop", [](Sink& s) { s.stop(); });
  } catch (const std::exception&) {
    // Nothing is left to report it to: the session's files and manifest are written.
  }
}

void SinkWorker::start() {
  inst_.call("start", [](Sink& s) { s.start(); });
  thread_ = std::thread([this] { loop(); });
}

bool SinkWorker::wants(int cycle, double time_s) {
  {
    const std::lock_guard lock(mutex_);
    if (failed_) return false;
  }
  try {
    if (inst_.call("wants", [&](const Sink& s) { return s.wants(cycle, time_s); })) return true;
  } catch (const PluginError& e) {
    fail(e.what());
    return false;
  }
  const std::lock_guard lock(mutex_);
  ++declined_;
  return false;
}

bool SinkWorker::wantsFinal() {
  {
    const std::lock_guard lock(mutex_);
    if (failed_) return false;
  }
  try {
    return inst_.call("wantsFinal", [](const Sink& s) { return s.wantsFinal(); });
  } catch (const PluginError& e) {
    fail(e.what());
    return false;
  }
}

void SinkWorker::offer(std::shared_ptr<const SinkFrame> frame, bool last) {
  std::unique_lock lock(mutex_);
  ++offered_;
  if (failed_) {
    ++dropped_;
    return;
  }
  if (queue_.size() >= capacity_) {
    if (when_full_ == SinkConfig::WhenFull::kWait) {
      const auto t0 = std::chrono::steady_clock::now();
      changed_.wait(lock, [&] { return queue_.size() < capacity_ || failed_; });
      waited_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (failed_) {
        ++dropped_;
        return;
      }
    } else if (when_full_ == SinkConfig::WhenFull::kDropNewest && !last) {
      ++dropped_;
      return;
    } else {  // drop_oldest, and the final frame under drop_newest (it always gets in)
      queue_.pop_front();
      ++dropped_;
    }
  }
  last_queued_ = frame->cycle;
  queue_.push_back(std::move(frame));
  lock.unlock();
  changed_.notify_all();
}

void SinkWorker::finish(const SinkSummary& summary) {
  std::unique_lock lock(mutex_);
  if (!thread_.joinable()) return;
  summary_ = summary;
  changed_.notify_all();
  changed_.wait(lock, [&] { return done_; });
}

void SinkWorker::fail(const std::string& what) {
  const std::lock_guard lock(mutex_);
  if (failed_) return;
  failed_ = true;
  error_ = what;
  dropped_ += queue_.size();
  queue_.clear();
  changed_.notify_all();
}

void SinkWorker::loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return closing_ || !queue_.empty() || summary_; });
    if (closing_) break;
    if (!queue_.empty()) {
      const std::shared_ptr<const SinkFrame> frame = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      changed_.notify_all();  // room in the queue
      bool ok = true;
      try {
        inst_.call("consume", [&](Sink& s) { s.consume(*frame); });
      } catch (const PluginError& e) {
        fail(e.what());
        ok = false;
      }
      lock.lock();
      if (ok) ++delivered_;
      continue;
    }
    // The queue is empty and the session has ended.
    if (!failed_) {
      const SinkSummary summary = *summary_;
      lock.unlock();
      try {
        inst_.call("finish", [&](Sink& s) { s.finish(summary); });
      } catch (const PluginError& e) {
        fail(e.what());
      }
      lock.lock();
    }
    break;
  }
  done_ = true;
  changed_.notify_all();
}

Json SinkWorker::stats() const {
  const std::lock_guard lock(mutex_);
  Json j = Json::object();
  j["frames_offered"] = offered_;
  j["frames_delivered"] = delivered_;
  j["frames_dropped"] = dropped_;
  j["cycles_declined"] = declined_;
  j["waited_s"] = waited_s_;
  j["failed"] = failed_;
  j["error"] = failed_ ? Json(error_) : Json(nullptr);
  return j;
}

std::string SinkWorker::failure() const {
  const std::lock_guard lock(mutex_);
  if (!failed_) return {};
  return error_ + "; its later frames were dropped (" + std::to_string(dropped_) +
         " in all), the session's own files are complete";
}

}  // namespace gridfuse::detail

namespace gridfuse {

std::shared_ptr<const SinkFrame> Session::Impl::frame(const detail::RunState& st,
                                                      double time) const {
  auto f = std::make_shared<SinkFrame>();
  f->cycle = st.cycle;
  f->time_s = time;
  f->pose = st.pose;
  for (const detail::FusionSlot& s : fusions) {
    SinkMap m{s.inst.cfg.name, SinkMap::Source::kFusion, shownCopy(s.global.decision),
              std::nullopt};
    for (const Layer& l : s.global.layers) {
      if (l.kind == Layer::Kind::kProbability || l.kind == Layer::Kind::kLogOdds) {
        m.probability = layerProbability({l.name, l.kind, l.neutral, shownCopy(l.grid)});
        break;
      }
    }
    f->maps.push_back(std::move(m));
    // measure() appended one row per sensor for this cycle.
    const std::size_t n = std::min(s.rows.size(), sensors.size());
    for (std::size_t r = s.rows.size() - n; r < s.rows.size(); ++r) {
      const MeasureRow& row = s.rows[r];
      f->measures.push_back({s.inst.cfg.name, sensors[row.sensor].inst.cfg.name, row.type1,
                             row.type2, row.report.weight});
    }
  }
  for (const detail::SensorSlot& s : sensors)
    f->maps.push_back(
        {s.inst.cfg.name, SinkMap::Source::kSensor, shownCopy(s.global), std::nullopt});
  return f;
}

void Session::Impl::offerSinks(const detail::RunState& st, double time) {
  std::shared_ptr<const SinkFrame> made;  // one copy of the maps for every sink that wants them
  for (const auto& sink : sinks) {
    if (!sink->wants(st.cycle, time)) continue;
    if (!made) made = frame(st, time);
    sink->offer(made);
  }
}

void Session::Impl::finishSinks(const detail::RunState& st) {
  // The final maps reach every sink that wants them, whether or not it took the last cycle.
  std::shared_ptr<const SinkFrame> last;
  const SinkSummary summary{st.cycle, st.result.sim_time_s, st.result.distance_cm,
                            st.result.end_reason};
  for (const auto& sink : sinks) {
    if (st.cycle > 0 && sink->lastQueued() != st.cycle && sink->wantsFinal()) {
      if (!last) last = frame(st, st.result.sim_time_s);
      sink->offer(last, true);
    }
    sink->finish(summary);
  }
}

}  // namespace gridfuse
