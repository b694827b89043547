#pragma once
// docs/ACCURACY.md from the modules' accuracy-versus-time sweeps: one log–log figure per module
// (error against cost, one panel per sweep, the default setting marked), a table per sweep as
// Markdown and CSV, and the reference each error is measured against.
#include <filesystem>
#include <string>
#include <vector>

#include "core/accuracy.hpp"
#include "core/atomic_directory.hpp"
#include "report/csv.hpp"
#include "report/gnuplot.hpp"

namespace scincus::report {

// One module's figure: a panel per sweep, points labelled by setting, the default in its own
// series. Named "accuracy_<module>".
Figure accuracy_figure(const std::vector<core::AccuracySweep>& module_sweeps);

CsvTable accuracy_table(const core::AccuracySweep& sweep);

struct AccuracyPageInput {
  std::vector<core::AccuracySweep> sweeps;  // grouped by module in the order given
  std::string command;                      // the command line that produced them
  std::string machine;                      // one line about where it ran
  bool quick = false;
  std::vector<std::string> elsewhere;  // Markdown lines: accuracy settings measured in other pages
};

// The Markdown page. Figures are linked as figures/accuracy_<module>.png and tables as
// tables/accuracy_<module>_<k>.csv, relative to the page.
std::string accuracy_markdown(const AccuracyPageInput& input);

// Writes ACCURACY.md, figures/accuracy_<module>.{dat,gp,png,svg} and tables/*.csv into the
// folder's staging and commits it: the folder follows the output-folder rule (core::
// AtomicDirectory: new, empty or written by scincus, with a .scincus-manifest listing its files;
// only those are replaced, other files in it are left alone; a folder of the user's is refused).
// `scincus bench accuracy` opens the folder before its sweeps run, so that a refusal comes first.
void write_accuracy_page(core::AtomicDirectory& folder, const AccuracyPageInput& input,
                         const RenderOptions& figures = {});
// The same, opening the folder here.
void write_accuracy_page(const std::filesystem::path& folder, const AccuracyPageInput& input,
                         const RenderOptions& figures = {});

}  // namespace scincus::report
