#include "distributed/mpi_run.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <mpi.h>

#include "distributed/coordinator.h"
#include "graph/interrupter.h"

namespace utx::distributed {
namespace {

constexpr int kRequestTag = 1;
constexpr int kFirstReplyTag = 16;
constexpr int kReplyTags = 30000;  // MPI guarantees tags up to 32767
constexpr auto kPollInterval = std::chrono::microseconds(250);
constexpr const char* kTilesStage = "<tiles>";

void check(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw std::runtime_error(std::string("MPI ") + call + " failed: " + std::string(text, length));
}

// MPI's blocking calls spin on the core; this polls and sleeps, so that a rank waiting for the
// others gives the core to a rank that works.
void wait_politely(MPI_Request& request) {
  int done = 0;
  for (;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    std::this_thread::sleep_for(kPollInterval);
  }
}

void send_text(MPI_Comm comm, int to, int tag, const std::string& text) {
  MPI_Request request;
  check(MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, comm, &request), "MPI_Isend");
  wait_politely(request);
}

std::string receive_text(MPI_Comm comm, int from, int tag) {
  int flag = 0;
  MPI_Status status;
  for (;;) {
    check(MPI_Iprobe(from, tag, comm, &flag, &status), "MPI_Iprobe");
    if (flag) break;
    std::this_thread::sleep_for(kPollInterval);
  }
  int size = 0;
  check(MPI_Get_count(&status, MPI_CHAR, &size), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(size), '\0');
  check(MPI_Recv(text.data(), size, MPI_CHAR, status.MPI_SOURCE, tag, comm, MPI_STATUS_IGNORE), "MPI_Recv");
  return text;
}

Coordinator::Wait wait_from_message(int value) {
  switch (value) {
    case static_cast<int>(Coordinator::Wait::ForEveryRank): return Coordinator::Wait::ForEveryRank;
    case static_cast<int>(Coordinator::Wait::ForFirstRank): return Coordinator::Wait::ForFirstRank;
    default: return Coordinator::Wait::UnlessStopped;
  }
}

struct Outcome {
  std::string failure;
  bool cancelled = false;
};

}  // namespace

class MpiRun::Impl : public graph::WorkShare {
 public:
  explicit Impl(std::atomic<bool>* cancel) : cancel_(cancel) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_MULTIPLE) {
      MPI_Finalize();
      throw std::runtime_error("this MPI library does not support MPI_THREAD_MULTIPLE, which utexgen's ranks need");
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "MPI_Comm_dup");
    MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    if (rank_ == 0) {
      coordinator_ = std::make_unique<Coordinator>(ranks_);
      server_ = std::thread([this] { serve(); });
    }
  }

  ~Impl() override {
    try {
      if (rank_ == 0) {
        {
          std::unique_lock lock(mutex_);
          goodbyes_seen_.wait(lock, [&] { return goodbyes_ == ranks_ - 1; });
        }
        server_stop_.store(true);
        server_.join();
      } else {
        (void)call({{"op", "bye"}});
      }
      MPI_Comm_free(&comm_);
    } catch (const std::exception&) {
      // Nothing to report to: the job ends, mpirun notices a rank that went away.
    }
    MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }

  void split(const std::string& stage, std::size_t count, const std::function<void(std::size_t)>& item) override {
    settle(stage, attempt([&] {
             while (const auto i = claim(stage, count)) item(*i);
           }),
           Coordinator::Wait::UnlessStopped);
  }

  void on_first_rank(const std::string& stage, const std::function<void()>& produce) override {
    settle(stage, rank_ == 0 ? attempt(produce) : Attempt{}, Coordinator::Wait::ForFirstRank);
  }

  std::optional<std::size_t> claim(const std::string& stage, std::size_t count) {
    if (rank_ == 0) return coordinator_->claim(0, stage, count);
    const nlohmann::json reply = call({{"op", "claim"}, {"stage", stage}, {"count", count}});
    note_cancel(reply);
    if (reply.at("item").is_null()) return std::nullopt;
    return reply.at("item").get<std::size_t>();
  }

  Outcome finish(const std::string& stage, const std::string& error, Coordinator::Wait wait) {
    if (rank_ != 0) {
      const nlohmann::json reply = call({{"op", "finish"},
                                         {"stage", stage},
                                         {"error", error},
                                         {"wait", static_cast<int>(wait)}});
      note_cancel(reply);
      return {reply.at("failure").get<std::string>(), reply.at("cancelled").get<bool>()};
    }
    struct Result {
      std::mutex mutex;
      std::condition_variable ready;
      std::optional<Outcome> outcome;
    };
    auto result = std::make_shared<Result>();
    coordinator_->finish(
        0, stage, error,
        [result](const std::string& failure, bool cancelled) {
          std::lock_guard lock(result->mutex);
          result->outcome = Outcome{failure, cancelled};
          result->ready.notify_all();
        },
        wait);
    std::unique_lock lock(result->mutex);
    result->ready.wait(lock, [&] { return result->outcome.has_value(); });
    if (result->outcome->cancelled) cancel_->store(true);
    return *result->outcome;
  }

  void stop_everything(const std::string& reason) {
    if (rank_ == 0) coordinator_->stop(0, reason, false);
    else send({{"op", "stop"}, {"reason", reason}});
  }

  void halt(const std::string& stage) { coordinator_->halt(stage); }

  void set_handler(MessageHandler handler) {
    std::lock_guard lock(mutex_);
    handler_ = std::move(handler);
  }

  // One-way: no reply is awaited.
  void send(const nlohmann::json& message) {
    pass_on_local_cancel();
    send_text(comm_, 0, kRequestTag, message.dump());
  }

 private:
  // This rank's part of a stage: its exception, kept to be rethrown once the others know (a
  // cancel is no failure to report).
  struct Attempt {
    std::exception_ptr own;
    std::string error;
  };
  static Attempt attempt(const std::function<void()>& work) {
    Attempt a;
    try {
      work();
    } catch (const graph::Cancelled&) {
      a.own = std::current_exception();
    } catch (const std::exception& e) {
      a.own = std::current_exception();
      a.error = e.what();
    }
    return a;
  }

  // Rethrows this rank's own exception first (its cause is the one to act on), then what the
  // other ranks reported.
  void settle(const std::string& stage, const Attempt& mine, Coordinator::Wait wait) {
    const Outcome outcome = finish(stage, mine.error, wait);
    if (mine.own) std::rethrow_exception(mine.own);
    if (outcome.cancelled) throw graph::Cancelled();
    if (!outcome.failure.empty()) throw graph::WorkShareError(stage + " failed on another rank: " + outcome.failure);
  }

  nlohmann::json call(nlohmann::json message) {
    const int tag = kFirstReplyTag + static_cast<int>(next_reply_++ % kReplyTags);
    message["reply"] = tag;
    send(message);
    // The wait for the reply is where an interrupt of this rank is passed on, so that the others
    // stop waiting for it.
    int flag = 0;
    MPI_Status status;
    for (;;) {
      pass_on_local_cancel();
      check(MPI_Iprobe(0, tag, comm_, &flag, &status), "MPI_Iprobe");
      if (flag) break;
      std::this_thread::sleep_for(kPollInterval);
    }
    return nlohmann::json::parse(receive_text(comm_, 0, tag));
  }

  void pass_on_local_cancel() {
    if (rank_ == 0 || cancel_ == nullptr || !cancel_->load() || cancel_sent_.exchange(true)) return;
    send_text(comm_, 0, kRequestTag, nlohmann::json{{"op", "cancel"}}.dump());
  }

  void note_cancel(const nlohmann::json& reply) {
    if (reply.value("cancelled", false) && cancel_ != nullptr) cancel_->store(true);
  }

  void reply(int to, int tag, const nlohmann::json& message) { send_text(comm_, to, tag, message.dump()); }

  // Rank 0: answers the other ranks until every one has said goodbye.
  void serve() {
    while (!server_stop_.load()) {
      if (cancel_ != nullptr && cancel_->load() && !cancel_sent_.exchange(true)) coordinator_->stop(0, {}, true);
      int flag = 0;
      MPI_Status status;
      if (MPI_Iprobe(MPI_ANY_SOURCE, kRequestTag, comm_, &flag, &status) != MPI_SUCCESS) break;
      if (!flag) {
        std::this_thread::sleep_for(kPollInterval);
        continue;
      }
      try {
        const int from = status.MPI_SOURCE;
        handle(from, nlohmann::json::parse(receive_text(comm_, from, kRequestTag)));
      } catch (const std::exception& e) {
        coordinator_->stop(0, std::string("the coordinator failed: ") + e.what(), false);
      }
    }
  }

  void handle(int from, const nlohmann::json& message) {
    const std::string op = message.at("op").get<std::string>();
    const int tag = message.value("reply", 0);
    if (op == "claim") {
      const auto item = coordinator_->claim(from, message.at("stage").get<std::string>(), message.at("count").get<std::size_t>());
      reply(from, tag, {{"item", item ? nlohmann::json(*item) : nlohmann::json()}, {"cancelled", coordinator_->cancelled()}});
    } else if (op == "finish") {
      coordinator_->finish(
          from, message.at("stage").get<std::string>(), message.at("error").get<std::string>(),
          [this, from, tag](const std::string& failure, bool cancelled) {
            reply(from, tag, {{"failure", failure}, {"cancelled", cancelled}});
          },
          wait_from_message(message.value("wait", 0)));
    } else if (op == "cancel") {
      coordinator_->stop(from, {}, true);
      if (cancel_ != nullptr) cancel_->store(true);
    } else if (op == "stop") {
      coordinator_->stop(from, message.value("reason", std::string()), false);
    } else if (op == "message") {
      MessageHandler handler;
      {
        std::lock_guard lock(mutex_);
        handler = handler_;
      }
      if (handler) handler(from, message.at("body"));
    } else if (op == "bye") {
      reply(from, tag, nlohmann::json::object());
      std::lock_guard lock(mutex_);
      ++goodbyes_;
      goodbyes_seen_.notify_all();
    } else {
      throw std::runtime_error("unknown request '" + op + "' from rank " + std::to_string(from));
    }
  }

  std::atomic<bool>* cancel_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  int ranks_ = 1;
  std::unique_ptr<Coordinator> coordinator_;
  std::thread server_;
  std::atomic<bool> server_stop_{false};
  std::atomic<bool> cancel_sent_{false};
  std::atomic<unsigned> next_reply_{0};
  std::mutex mutex_;  // guards handler_, goodbyes_
  std::condition_variable goodbyes_seen_;
  MessageHandler handler_;
  int goodbyes_ = 0;
};

MpiRun::MpiRun(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MpiRun::~MpiRun() = default;

std::unique_ptr<MpiRun> MpiRun::start(std::atomic<bool>* cancel) {
  return std::unique_ptr<MpiRun>(new MpiRun(std::make_unique<Impl>(cancel)));
}

int MpiRun::rank() const { return impl_->rank(); }
int MpiRun::ranks() const { return impl_->ranks(); }
graph::WorkShare& MpiRun::share() { return *impl_; }

std::optional<std::size_t> MpiRun::next_tile(std::size_t tile_count) { return impl_->claim(kTilesStage, tile_count); }

std::string MpiRun::tiles_finished(const std::string& error) {
  return impl_->finish(kTilesStage, error, Coordinator::Wait::ForEveryRank).failure;
}

void MpiRun::stop_everything(const std::string& reason) { impl_->stop_everything(reason); }

void MpiRun::halt_tiles() { impl_->halt(kTilesStage); }

void MpiRun::set_message_handler(MessageHandler handler) { impl_->set_handler(std::move(handler)); }

void MpiRun::send_to_first_rank(const nlohmann::json& message) { impl_->send({{"op", "message"}, {"body", message}}); }

}  // namespace utx::distributed
