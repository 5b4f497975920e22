// `seqsim view RUN_DIR`: the interactive page of a finished run, RUN_DIR/view/index.html.

#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/output/view_page.hpp"
#include "static_server.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
int view_command(const std::vector<std::string>& args) {
  ViewOptions options;
  int port = -1;
  po::options_description general("Options");
  general.add_options()
      ("help,h", "print this help and exit")
      ("max-vertices", po::value(&options.max_vertices)->default_value(options.max_vertices),
       "frames with more vertices are decimated to at most this many on the page (0 = never)")
      ("serve", po::value(&port)->implicit_value(8000)->value_name("PORT"),
       "after writing the page, serve it on http://127.0.0.1:PORT/ until stopped (PORT 0: any free port)")
      ("quiet,q", "no progress and no summary line");
  std::string directory;
  const auto vm = parse_with_directory(args, general, directory);
  if (vm.count("help")) {
    std::cout << "Usage: seqsim view RUN_DIR [options]\n\n"
                 "Writes RUN_DIR/view/index.html, an interactive page of a finished run that opens\n"
                 "from disk in a browser, offline: the distance matrix of each descriptor, the two\n"
                 "frames of a pair in 3D, similarity curves, transitions, ROC curves (after seqsim\n"
                 "eval) and playback of the sequence or a seqsim path playlist. See docs/viewer.md.\n\n"
              << general;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  if (options.max_vertices < 0) throw OptionError("--max-vertices must be 0 or more");
  if (vm.count("serve") && (port < 0 || port > 65535)) throw OptionError("--serve: the port must be in [0, 65535]");
  const bool quiet = vm.count("quiet") > 0;
  options.show_progress = show_progress(quiet);
  options.assets_directory = std::filesystem::path(find_viz_file("viewer/index.html")).parent_path().string();
  if (const char* three = std::getenv("SEQSIM_THREE_DIR")) options.three_directory = three;
  const ViewSummary summary = write_view_page(directory, options);
  if (!quiet)
    std::fprintf(stderr, "seqsim: %zu frames (%zu vertices%s%s), %.1f MB of data -> %s\n", summary.frames,
                 summary.vertices, summary.decimated ? ", decimated" : "",
                 summary.shared_faces ? ", one face list" : "", static_cast<double>(summary.bytes) / 1e6,
                 summary.index_html.c_str());
  if (vm.count("serve")) {
    serve_directory(directory + "/view", port);
  } else if (!quiet) {
    std::fprintf(stderr, "seqsim: open it in a browser: file://%s\n",
                 std::filesystem::absolute(summary.index_html).lexically_normal().c_str());
  }
  return 0;
}

}  // namespace seqsim::app
