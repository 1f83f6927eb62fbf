// manifold_splines: command-line front end of the CGAL Manifold_splines package.
// Each sub-command lives in its own header (command_*.h) and is a thin layer over the library.
#include "Tool_support.h"
#include "command_build.h"
#include "command_demo.h"
#include "command_fit.h"
#include "command_one_form.h"
#include "command_polycube.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <iostream>

int main(int argc, char** argv)
{
  // an interrupted run removes its staging folder and temporary files
  ms_tool::install_interrupt_cleanup();
  CLI::App app{"manifold_splines " MANIFOLD_SPLINES_VERSION
               " -- smooth spline surfaces and functions over triangle meshes of any topology\n\n"
               "Exit codes: 0 success; 1 invalid input or arguments (the message names the problem);\n"
               "2 completed but a requested tolerance was not met (outputs written), or a valid input that the\n"
               "method cannot handle yet (the message says why; nothing written); 3 internal failure of a\n"
               "numerical self-check. Outputs of one run are written all or nothing, never over an input or\n"
               "over files this tool did not write (see --overwrite); warnings and progress go to stderr."};
  app.set_version_flag("--version", std::string("manifold_splines ") + MANIFOLD_SPLINES_VERSION);
  app.require_subcommand(1);
  std::function<int()> action;
  ms_tool::register_demo_command(app, action);
  ms_tool::register_build_command(app, action);
  ms_tool::register_fit_command(app, action);
  ms_tool::register_fit_demo_command(app, action);
  ms_tool::register_one_form_command(app, action);
  ms_tool::register_polycube_command(app, action);
  try {
    app.parse(argc, argv);
  } catch(const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ms_tool::invalid_input;
  }
  try {
    return action ? action() : ms_tool::invalid_input;
  } catch(const CGAL::Manifold_splines::Unsupported_configuration& e) {
    // a valid surface whose singular neighbourhoods or holes the method cannot cut out yet: a
    // limitation, not a bug
    std::cerr << "manifold_splines: cannot handle this input yet: " << e.what() << "\n";
    return ms_tool::unsupported_input;
  } catch(const CGAL::Manifold_splines::Numerical_failure& e) {
    std::cerr << "manifold_splines: internal failure: " << e.what() << "\n";
    return ms_tool::internal_failure;
  } catch(const CGAL::Manifold_splines::Invalid_knot_configuration& e) {
    // the input was validated before: no valid knot clouds on the domain built from it is a limitation
    // of the construction on that domain, not bad input
    std::cerr << "manifold_splines: cannot handle this input yet: " << e.what() << "\n";
    return ms_tool::unsupported_input;
  } catch(const std::bad_alloc&) {
    std::cerr << "manifold_splines: error: out of memory\n";
    return ms_tool::invalid_input;
  } catch(const CGAL::Manifold_splines::Error& e) {
    std::cerr << "manifold_splines: error: " << e.what() << "\n";
    return ms_tool::invalid_input;
  } catch(const std::filesystem::filesystem_error& e) {
    std::cerr << "manifold_splines: error writing the outputs: " << e.what() << "\n";
    return ms_tool::invalid_input;
  } catch(const std::exception& e) {
    std::cerr << "manifold_splines: error: " << e.what() << "\n";
    return ms_tool::invalid_input;
  }
}
