#pragma once
// Ctrl-C / SIGTERM for the long-running verbs: while a CancelOnInterrupt lives, the first signal
// sets its flag, which the job polls. The resumable batch verbs (generate, dataset import, annotate
// fit) then stop at a frame boundary with every finished frame on disk (the same command resumes),
// annotate serve shuts down, and run ends its stream and still writes its outputs and summary. A
// second signal exits at once with status 130. The default handlers come back when it goes out of
// scope, also on an error.
#include <atomic>

namespace handforge::apps {

class CancelOnInterrupt {
 public:
  CancelOnInterrupt();
  ~CancelOnInterrupt();
  CancelOnInterrupt(const CancelOnInterrupt&) = delete;
  CancelOnInterrupt& operator=(const CancelOnInterrupt&) = delete;

  // The flag the job polls (GenerateOptions::cancel, LiveOptions::cancel and the like).
  std::atomic<bool>* flag() const;
};

}  // namespace handforge::apps
