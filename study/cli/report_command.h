#pragma once
// `whipple report [--db FILE] [--study NAME] --out DIR
//                 [--threat velocity=V,mass=M,shield=S]` (docs/reports.md):
// design charts and a report of one study, read from the store.
// Exit status 0: written; 2: bad input or no gnuplot, DIR untouched.
#include <string>

#include "reports/report.h"

namespace CLI {
class App;
}

namespace whipple::study {

void register_report(CLI::App& app);

// `velocity=7km/s,mass=0.11g/cm,shield=1.4mm` -> the threat in SI; any subset
// of the three keys. Throws std::invalid_argument naming the bad part.
reports::Threat parse_threat(const std::string& text);

}  // namespace whipple::study
