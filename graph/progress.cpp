#include "graph/progress.h"

#include <cmath>
#include <map>
#include <mutex>
#include <ostream>

#include <nlohmann/json.hpp>

namespace utx::graph {

namespace {

using Clock = std::chrono::steady_clock;

class TerminalProgress final : public ProgressSink {
 public:
  TerminalProgress(std::ostream& out, std::chrono::milliseconds interval) : out_(out), interval_(interval) {}

  void run_started(const std::string& pipeline, std::size_t total_tiles) override {
    std::lock_guard lock(mutex_);
    pipeline_ = pipeline;
    total_ = total_tiles;
    redraw(true);
  }
  void node_started(const std::string& node, const std::string& tile) override {
    std::lock_guard lock(mutex_);
    running_[label(node, tile)] = 0;
    redraw(false);
  }
  void node_finished(const std::string& node, const std::string& tile, NodeRunStatus) override {
    std::lock_guard lock(mutex_);
    running_.erase(label(node, tile));
    redraw(false);
  }
  void progress(const ProgressEvent& e) override {
    std::lock_guard lock(mutex_);
    auto it = running_.find(label(e.node, e.tile));
    if (it != running_.end()) it->second = e.fraction;
    redraw(false);
  }
  void tile_finished(const std::string&, TileStatus status) override {
    std::lock_guard lock(mutex_);
    ++finished_;
    if (status == TileStatus::Failed) ++failed_;
    redraw(false);
  }
  void run_finished(const RunReport&) override {
    std::lock_guard lock(mutex_);
    running_.clear();
    redraw(true);
    out_ << "\n" << std::flush;
  }

 private:
  static std::string label(const std::string& node, const std::string& tile) {
    return tile.empty() ? node : node + "@" + tile;
  }
  void redraw(bool force) {
    const auto now = Clock::now();
    if (!force && now - last_ < interval_) return;
    last_ = now;
    std::string line = "\r" + pipeline_ + " tiles " + std::to_string(finished_) + "/" + std::to_string(total_);
    if (failed_ > 0) line += " (" + std::to_string(failed_) + " failed)";
    if (!running_.empty()) line += " | running:";
    for (const auto& [name, fraction] : running_) {
      line += " " + name;
      if (fraction > 0) line.append(" ").append(std::to_string(static_cast<int>(std::lround(fraction * 100)))).append("%");
    }
    out_ << line << "\x1b[K" << std::flush;  // erase what a longer previous line left
  }

  std::mutex mutex_;
  std::ostream& out_;
  std::chrono::milliseconds interval_;
  Clock::time_point last_{};
  std::string pipeline_;
  std::size_t total_ = 0, finished_ = 0, failed_ = 0;
  std::map<std::string, double> running_;
};

class JsonLinesProgress final : public ProgressSink {
 public:
  JsonLinesProgress(std::ostream& out, std::chrono::milliseconds interval) : out_(out), interval_(interval) {}

  void run_started(const std::string& pipeline, std::size_t total_tiles) override {
    write({{"event", "run_started"}, {"pipeline", pipeline}, {"tiles", total_tiles}});
  }
  void node_started(const std::string& node, const std::string& tile) override {
    write({{"event", "node_started"}, {"node", node}, {"tile", tile}});
  }
  void node_finished(const std::string& node, const std::string& tile, NodeRunStatus status) override {
    {
      std::lock_guard lock(mutex_);
      last_progress_.erase(node + "\n" + tile);
    }
    write({{"event", "node_finished"}, {"node", node}, {"tile", tile}, {"status", to_string(status)}});
  }
  void progress(const ProgressEvent& e) override {
    {
      std::lock_guard lock(mutex_);
      const auto now = Clock::now();
      const std::string key = e.node + "\n" + e.tile;
      auto it = last_progress_.find(key);
      if (it != last_progress_.end() && e.fraction < 1.0 && now - it->second < interval_) return;
      last_progress_[key] = now;
    }
    nlohmann::json j = {{"event", "progress"}, {"node", e.node}, {"tile", e.tile}, {"fraction", e.fraction}};
    if (!e.message.empty()) j["message"] = e.message;
    write(j);
  }
  void tile_finished(const std::string& tile, TileStatus status) override {
    write({{"event", "tile_finished"}, {"tile", tile}, {"status", to_string(status)}});
  }
  void run_finished(const RunReport& report) override {
    write({{"event", "run_finished"},
           {"ok", report.ok()},
           {"done", report.count(TileStatus::Done)},
           {"failed", report.count(TileStatus::Failed)}});
  }

 private:
  void write(const nlohmann::json& j) {
    std::lock_guard lock(mutex_);
    out_ << j.dump() << "\n" << std::flush;
  }

  std::mutex mutex_;
  std::ostream& out_;
  std::chrono::milliseconds interval_;
  std::map<std::string, Clock::time_point> last_progress_;
};

}  // namespace

std::unique_ptr<ProgressSink> make_terminal_progress(std::ostream& terminal, std::chrono::milliseconds min_interval) {
  return std::make_unique<TerminalProgress>(terminal, min_interval);
}

std::unique_ptr<ProgressSink> make_json_lines_progress(std::ostream& out, std::chrono::milliseconds min_interval) {
  return std::make_unique<JsonLinesProgress>(out, min_interval);
}

}  // namespace utx::graph
