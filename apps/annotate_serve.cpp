// handforge annotate serve: the annotator's browser UI on a local web server (annotator/web).
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "annotator/web/annotate_server.h"
#include "apps/cancel_on_interrupt.h"
#include "apps/segment_model_option.h"
#include "apps/verb.h"

namespace handforge::apps {
namespace {

using annotator::web::ServeOptions;

const Verb annotate_serve_verb("annotate serve", [](CLI::App& annotate) {
  auto o = std::make_shared<ServeOptions>();
  auto* cmd = annotate.add_subcommand(
      "serve",
      "Serve the annotator's browser UI for one dataset (docs/annotator.md, 'Browser UI'): frame list with status "
      "(new, clicked, fitted, flagged, accepted) and filters; the depth with a colour map, zoom and pan; the 21 "
      "joints in a fixed order, left click = visible, right click = occluded (thesis §4.1.1), drag to move, undo / "
      "redo; Fit (pose database + PSO, in the background), overlaying the fitted skeleton and rendered "
      "silhouette; Accept; Track forward (fit the following frames, stop at the next flagged one). Every change "
      "is saved at once, atomically, into DATA/annotate/ (clicks.jsonl and annotations.jsonl in the formats of "
      "'annotate fit', plus one versioned file per frame): closing the tab or stopping the server loses "
      "nothing. Binds to 127.0.0.1 unless --host is given; prints the URL; Ctrl-C stops.");
  cmd->add_option("--data", o->data, "Native dataset to annotate (e.g. a capture imported with 'handforge dataset import')")
      ->required();
  cmd->add_option("--posedb", o->posedb, "Pose database ('handforge posedb build') for the fits")->required();
  cmd->add_option("--port", o->port, "TCP port; 0 = any free port (the URL printed says which)")->default_val(8080);
  cmd->add_option("--host", o->host,
                  "Address to listen on. The UI has no login: only give a non-loopback address on a trusted network")
      ->default_val("127.0.0.1");
  cmd->add_option("--threads", o->threads, "Fit engine threads, 0 = all cores")->default_val(0);
  cmd->add_option("--max-track", o->max_track_frames, "Frames one 'Track forward' fits at most")->default_val(100);
  cmd->add_option("--seed", o->seed, "Seed of the particle swarm")->default_val(1);
  cmd->add_option("--particles", o->particles, "PSO particles")->default_val(64);
  cmd->add_option("--generations", o->generations, "PSO generations")->default_val(30);
  cmd->add_flag("--full-mesh-fit", o->full_mesh_fit,
                "Render the PSO's hypotheses with the full default mesh instead of the bundled fitting mesh");
  auto segment_model = std::make_shared<std::string>();
  cmd->add_option("--segment-model", *segment_model,
                  "Segmentation forest ('handforge train --kind segmentation') applied before the blob and its wrist "
                  "cut, as in 'annotate fit --segment-model'");
  cmd->add_option("--max-energy", o->max_energy, "Flag fits whose total energy exceeds this")->default_val(o->max_energy);
  cmd->add_option("--max-depth-energy", o->max_depth_energy,
                  "Flag fits whose depth term (mean clamped depth error, mm per observed pixel) exceeds this")
      ->default_val(o->max_depth_energy);
  cmd->add_option("--max-click-mm", o->max_click3d_mm, "Flag fits farther from the visible clicks, mm (mean)")
      ->default_val(o->max_click3d_mm);
  cmd->add_option("--max-click-px", o->max_click2d_px, "Flag fits farther from the occluded clicks, px (mean)")
      ->default_val(o->max_click2d_px);
  cmd->callback([o, segment_model] {
    if (!segment_model->empty()) use_segment_model(*segment_model, o->foreground, o->foreground_name);
    const CancelOnInterrupt interrupt;
    annotator::web::AnnotateServer server(*o);
    std::cout << "handforge annotate serve: " << server.url() << "\n  " << server.summary() << "\n  Ctrl-C stops"
              << std::endl;
    if (o->host != "127.0.0.1" && o->host != "localhost" && o->host != "::1")
      std::cerr << "warning: listening on " << o->host << ": anyone who can reach it can change the annotations\n";
    std::atomic<bool> done{false};
    std::thread watcher([&] {
      while (!done && !interrupt.flag()->load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      server.stop();
    });
    server.run();
    done = true;
    watcher.join();
    std::cout << "stopped; everything was saved in " << o->data << "/annotate/" << std::endl;
  });
});

}  // namespace
}  // namespace handforge::apps
