#pragma once
// Ctrl-C / SIGTERM for the resumable batch verbs (generate, dataset import, annotate fit): while a
// CancelOnInterrupt lives, the first signal sets its flag, which the job polls to stop at a frame
// boundary with every finished frame on disk (the same command resumes); a second signal exits at
// once with status 130. The default handlers come back when it goes out of scope, also on an error.
#include <atomic>

namespace handforge::apps {

class CancelOnInterrupt {
 public:
  CancelOnInterrupt();
  ~CancelOnInterrupt();
  CancelOnInterrupt(const CancelOnInterrupt&) = delete;
  CancelOnInterrupt& operator=(const CancelOnInterrupt&) = delete;

  // The flag the job polls (GenerateOptions::cancel and the like).
  std::atomic<bool>* flag() const;
};

}  // namespace handforge::apps
