#include "renderer/render/multi_camera_renderer.h"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace sfsat {

// One FrameRenderer and the thread it lives on. Run(job) executes job on that
// thread (or inline when the worker has no thread) and Wait() blocks until it
// is done, so the caller can start jobs on all workers before waiting for any.
class MultiCameraRenderer::Worker {
 public:
  explicit Worker(bool own_thread) {
    if (own_thread) thread_ = std::thread([this] { Loop(); });
  }
  ~Worker() {
    // The renderer is destroyed on the thread that used it.
    Run([this] { renderer.reset(); });
    Wait();
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
      }
      wake_.notify_all();
      thread_.join();
    }
  }

  void Run(std::function<void()> job) {
    if (!thread_.joinable()) {
      job();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = std::move(job);
      busy_ = true;
    }
    wake_.notify_all();
  }

  void Wait() {
    if (!thread_.joinable()) return;
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
  }

  std::unique_ptr<FrameRenderer> renderer;

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stop_ || busy_; });
      if (busy_) {
        std::function<void()> job = std::move(job_);
        lock.unlock();
        job();
        lock.lock();
        busy_ = false;
        done_.notify_all();
        continue;
      }
      if (stop_) return;
    }
  }

  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> job_;
  bool busy_ = false;
  bool stop_ = false;
};

Status MultiCameraRenderOptions::Check() const {
  if (num_contexts < 1 || num_contexts > 64) {
    return Status::Error("MultiCameraRenderOptions.num_contexts: expected 1 to 64, got " +
                         std::to_string(num_contexts));
  }
  return render.Check();
}

MultiCameraRenderer::MultiCameraRenderer(const MultiCameraRenderOptions& options)
    : options_(options) {}

MultiCameraRenderer::~MultiCameraRenderer() = default;

StatusOr<std::unique_ptr<MultiCameraRenderer>> MultiCameraRenderer::Create(
    const MultiCameraRenderOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  std::unique_ptr<MultiCameraRenderer> multi(new MultiCameraRenderer(options));
  const bool threads = options.num_contexts > 1;
  std::vector<Status> statuses(options.num_contexts, Status::Ok());
  for (int i = 0; i < options.num_contexts; ++i) {
    multi->workers_.push_back(std::make_unique<Worker>(threads));
    Worker* worker = multi->workers_.back().get();
    worker->Run([worker, &options, &statuses, i] {
      auto renderer = FrameRenderer::Create(options.render);
      if (renderer.ok()) {
        worker->renderer = std::move(renderer).value();
      } else {
        statuses[i] = renderer.status();
      }
    });
  }
  for (auto& worker : multi->workers_) worker->Wait();
  for (const Status& s : statuses) SFSAT_RETURN_IF_ERROR(s);
  return multi;
}

Status MultiCameraRenderer::SetMesh(const AvatarMesh& mesh,
                                    const std::vector<BodyPart>& vertex_parts) {
  std::vector<Status> statuses(workers_.size(), Status::Ok());
  for (size_t i = 0; i < workers_.size(); ++i) {
    Worker* worker = workers_[i].get();
    worker->Run([worker, &mesh, &vertex_parts, &statuses, i] {
      statuses[i] = worker->renderer->SetMesh(mesh, vertex_parts);
    });
  }
  for (auto& worker : workers_) worker->Wait();
  for (const Status& s : statuses) SFSAT_RETURN_IF_ERROR(s);
  return Status::Ok();
}

Status MultiCameraRenderer::Render(const std::vector<Camera>& cameras,
                                   const std::vector<Eigen::Vector3f>& positions_in_world,
                                   const std::vector<Eigen::Vector3f>& normals_in_world,
                                   std::vector<RenderedView>* views) {
  views->resize(cameras.size());
  std::vector<Status> statuses(cameras.size(), Status::Ok());
  const size_t n = workers_.size();
  for (size_t w = 0; w < n; ++w) {
    Worker* worker = workers_[w].get();
    worker->Run([worker, w, n, &cameras, &positions_in_world, &normals_in_world, views, &statuses] {
      for (size_t c = w; c < cameras.size(); c += n) {
        statuses[c] = worker->renderer->Render(cameras[c], positions_in_world, normals_in_world,
                                               &(*views)[c]);
        if (!statuses[c].ok()) statuses[c] = statuses[c].WithContext("camera " + cameras[c].name);
      }
    });
  }
  for (auto& worker : workers_) worker->Wait();
  for (const Status& s : statuses) SFSAT_RETURN_IF_ERROR(s);
  return Status::Ok();
}

}  // namespace sfsat
