// SPDX-License-Identifier: BSD-3-Clause
#include "itaoParallel.h"

#include <algorithm>

namespace itao
{

int ResolveThreadCount(int requested)
{
  if (requested > 0)
  {
    return requested;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int numberOfThreads, StartFailure onFailure)
{
  const int n = ResolveThreadCount(numberOfThreads);
  try
  {
    for (int p = 1; p < n; ++p)
    {
      this->Workers.emplace_back([this, p]() { this->WorkerLoop(p); });
    }
  }
  catch (...)
  {
    if (onFailure == StartFailure::Throw)
    {
      this->Stop();
      throw;
    }
  }
}

ThreadPool::~ThreadPool()
{
  this->Stop();
}

void ThreadPool::RunJob(Job job, void* data, int participants)
{
  const int most = this->GetNumberOfThreads();
  const int n = participants <= 0 || participants > most ? most : participants;
  if (n > 1)
  {
    {
      std::lock_guard<std::mutex> lock(this->Mutex);
      this->CurrentJob = job;
      this->CurrentData = data;
      this->CurrentParticipants = n;
      this->Failure = nullptr;
      this->Busy = n - 1;
      ++this->Generation;
    }
    this->StartCondition.notify_all();
  }
  std::exception_ptr own;
  try
  {
    job(data, 0);
  }
  catch (...)
  {
    own = std::current_exception();
  }
  std::exception_ptr failure;
  if (n > 1)
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    this->DoneCondition.wait(lock, [this]() { return this->Busy == 0; });
    failure = this->Failure;
    this->Failure = nullptr;
  }
  if (own)
  {
    std::rethrow_exception(own);
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
}

void ThreadPool::WorkerLoop(int participant)
{
  std::uint64_t seen = 0;
  for (;;)
  {
    Job job;
    void* data;
    {
      std::unique_lock<std::mutex> lock(this->Mutex);
      this->StartCondition.wait(
        lock, [this, seen]() { return this->Quit || this->Generation != seen; });
      if (this->Quit)
      {
        return;
      }
      seen = this->Generation;
      if (participant >= this->CurrentParticipants)
      {
        continue; // not in this job
      }
      job = this->CurrentJob;
      data = this->CurrentData;
    }
    std::exception_ptr failure;
    try
    {
      job(data, participant);
    }
    catch (...)
    {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(this->Mutex);
    if (failure && !this->Failure)
    {
      this->Failure = failure;
    }
    if (--this->Busy == 0)
    {
      this->DoneCondition.notify_one();
    }
  }
}

void ThreadPool::Stop()
{
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Quit = true;
  }
  this->StartCondition.notify_all();
  for (auto& w : this->Workers)
  {
    w.join();
  }
  this->Workers.clear();
}

} // namespace itao
