// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoParallel.h
 * @brief ITAO's one threading mechanism: a persistent pool of threads that
 *        run one job at a time together with the calling thread, and the
 *        loops built on it (ParallelFor, ParallelInvoke), and one task
 *        beside them (RunBeside).
 *
 * The calling thread is always participant 0, so work that must stay on it
 * (an OpenGL context's rendering, progress reports) runs there. Nothing
 * here changes the floating-point mode of a thread.
 */
#ifndef itaoParallel_h
#define itaoParallel_h

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <future>
#include <mutex>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace itao
{

/// `requested` when > 0, else the number of hardware threads (at least 1).
int ResolveThreadCount(int requested);

class ThreadPool
{
public:
  /// What the constructor does when a worker thread cannot be started.
  enum class StartFailure
  {
    Throw,       ///< stops the workers already started, throws std::system_error
    RunWithFewer ///< keeps the workers that started
  };

  /// `numberOfThreads` participants (ResolveThreadCount: 0 = hardware
  /// threads): the calling thread and numberOfThreads - 1 workers.
  explicit ThreadPool(int numberOfThreads, StartFailure onFailure = StartFailure::Throw);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// The participants a Run can have (the workers and the calling thread).
  int GetNumberOfThreads() const { return static_cast<int>(this->Workers.size()) + 1; }

  /**
   * Calls job(p) on participants p = 0 .. n - 1 at once, n =
   * min(participants, GetNumberOfThreads()) (participants <= 0: all), p = 0
   * on the calling thread, and returns when every call has returned; then
   * rethrows the first exception one of them threw. The job shares its work
   * out itself. Not reentrant: a job must not Run on the same pool.
   */
  template <typename F>
  void Run(F&& job, int participants = 0)
  {
    this->RunJob(&ThreadPool::Call<typename std::remove_reference<F>::type>,
      const_cast<void*>(static_cast<const void*>(&job)), participants);
  }

private:
  using Job = void (*)(void* data, int participant);
  template <typename F>
  static void Call(void* data, int participant)
  {
    (*static_cast<F*>(data))(participant);
  }
  void RunJob(Job job, void* data, int participants);
  void WorkerLoop(int participant);
  void Stop();

  std::vector<std::thread> Workers;
  std::mutex Mutex;
  std::condition_variable StartCondition;
  std::condition_variable DoneCondition;
  Job CurrentJob = nullptr;
  void* CurrentData = nullptr;
  int CurrentParticipants = 0;
  std::exception_ptr Failure;
  std::uint64_t Generation = 0;
  int Busy = 0;
  bool Quit = false;
};

/**
 * Calls body(begin, end, participant) on consecutive ranges [begin, end) of
 * `chunk` indices (the last one shorter) that cover [0, count), each once;
 * the ranges go out in increasing order to whichever participant of `pool`
 * is free. Every participant's calls come in increasing order of begin.
 */
template <typename F>
void ParallelFor(ThreadPool& pool, std::size_t count, std::size_t chunk, F&& body)
{
  if (count == 0)
  {
    return;
  }
  chunk = chunk > 0 ? chunk : 1;
  const std::size_t chunks = (count + chunk - 1) / chunk;
  std::mutex next;
  std::size_t first = 0;
  auto job = [&](int participant) {
    for (;;)
    {
      std::size_t begin;
      {
        std::lock_guard<std::mutex> lock(next);
        begin = first;
        first += chunk;
      }
      if (begin >= count)
      {
        return;
      }
      body(begin, begin + chunk < count ? begin + chunk : count, participant);
    }
  };
  const int most = pool.GetNumberOfThreads();
  pool.Run(job, chunks < static_cast<std::size_t>(most) ? static_cast<int>(chunks) : most);
}

/**
 * Runs `caller` on the calling thread and, at the same time, `other` on a
 * worker of `pool`; with no worker, `caller` and then `other` on the calling
 * thread. Returns when both have returned (rethrowing as ThreadPool::Run).
 */
template <typename A, typename B>
void ParallelInvoke(ThreadPool& pool, A&& caller, B&& other)
{
  if (pool.GetNumberOfThreads() < 2)
  {
    caller();
    other();
    return;
  }
  auto job = [&](int participant) {
    if (participant == 0)
    {
      caller();
    }
    else
    {
      other();
    }
  };
  pool.Run(job, 2);
}

/**
 * `task` on a thread of its own when `concurrent`, for work that runs beside
 * a pool's jobs or other set-up steps; otherwise, or where no thread can be
 * started, on the thread that calls the future's get, then. Either way the
 * future's get gives its result (or rethrows what it threw).
 */
template <typename F>
std::future<std::invoke_result_t<std::decay_t<F>>> RunBeside(F&& task, bool concurrent = true)
{
  if (concurrent)
  {
    try
    {
      return std::async(std::launch::async, task);
    }
    catch (const std::system_error&)
    {
    }
  }
  return std::async(std::launch::deferred, std::forward<F>(task));
}

} // namespace itao

#endif
