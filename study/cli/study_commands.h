#pragma once
// The study subcommands of the CLI (docs/studies.md):
//   whipple plan STUDY.yaml [--db FILE] [--jobs N] [--threads-per-job M]
//   whipple run STUDY.yaml [--db FILE] [--jobs N] [--threads-per-job M] [--new] [--converge]
//   whipple run STUDY.yaml --executor slurm [--partition P] [--account A] [--time-limit T]
//               [--max-concurrent N] [--sbatch-arg=OPT]... [--runs-dir DIR]
//   whipple converge [--db FILE] [--series ID]... [--jobs N] [--threads-per-job M]
//   whipple status [--db FILE] [--study NAME]
//   whipple predict [--db FILE] [--study NAME]
//   whipple cancel [--db FILE] [--study NAME]
//   whipple query [--db FILE] series|runs|limits|checks [--where COND]... [--format table|csv|json]
//   whipple query [--db FILE] --sql "SELECT ..."
#include <iosfwd>

#include "db/store.h"

namespace CLI {
class App;
}

namespace whipple::study {

void register_plan(CLI::App& app);
void register_run(CLI::App& app);
void register_converge(CLI::App& app);
void register_status(CLI::App& app);
void register_cancel(CLI::App& app);
void register_query(CLI::App& app);
void register_predict(CLI::App& app);

enum class TableFormat { Table, Csv, Json };
void write_table(std::ostream& out, const db::Table& t, TableFormat f);

// `column OP value` (OP one of = != < <= > >= ~) → a condition; throws
// std::invalid_argument on a malformed one.
db::Store::Condition parse_condition(const std::string& text);

}  // namespace whipple::study
