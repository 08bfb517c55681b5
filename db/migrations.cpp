// The schema, as an ordered list of migrations keyed on PRAGMA user_version.
// A database at version k gets migrations k+1..latest, each in its own
// transaction. Append new steps; never edit a step that has shipped.
#include "db/store.h"

namespace whipple::db {

namespace {
const char* kV1 = R"SQL(
CREATE TABLE studies (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL,
  spec_hash     TEXT NOT NULL,
  spec_path     TEXT NOT NULL,
  spec_text     TEXT NOT NULL,
  created_at    TEXT NOT NULL,
  code_version  TEXT NOT NULL,
  archived      INTEGER NOT NULL DEFAULT 0
);
-- One current study per name; --new archives the old one.
CREATE UNIQUE INDEX studies_current_name ON studies(name) WHERE archived = 0;

CREATE TABLE series (
  id                        INTEGER PRIMARY KEY,
  study_id                  INTEGER NOT NULL REFERENCES studies(id),
  key                       TEXT NOT NULL,
  ordinal                   INTEGER NOT NULL,
  kind                      TEXT NOT NULL CHECK (kind IN ('threshold', 'sweep')),
  wall_type                 TEXT NOT NULL,
  wall_thickness_m          REAL,
  projectile_mass_kg_per_m  REAL,
  shield_thickness_m        REAL,
  velocity_m_per_s          REAL,
  variable                  TEXT NOT NULL,
  bracket_lo                REAL NOT NULL,
  bracket_hi                REAL NOT NULL,
  bound_lo                  REAL NOT NULL,
  bound_hi                  REAL NOT NULL,
  tolerance                 REAL NOT NULL,
  sweep_values              TEXT NOT NULL DEFAULT '[]',
  resolution                TEXT NOT NULL,
  sp_is_failure             INTEGER NOT NULL,
  inputs_json               TEXT NOT NULL,
  state                     TEXT NOT NULL DEFAULT 'pending',
  bracket_safe              REAL,
  bracket_fail              REAL,
  threshold                 REAL,
  threshold_uncertainty     REAL,
  e_max_b                   REAL,
  e_max_b_uncertainty       REAL,
  e_max_overlap             INTEGER NOT NULL DEFAULT 0,
  message                   TEXT NOT NULL DEFAULT '',
  UNIQUE (study_id, key)
);

CREATE TABLE runs (
  id               INTEGER PRIMARY KEY,
  series_id        INTEGER NOT NULL REFERENCES series(id),
  seq              INTEGER NOT NULL,
  value            REAL NOT NULL,
  state            TEXT NOT NULL DEFAULT 'pending'
                   CHECK (state IN ('pending', 'running', 'completed', 'failed', 'cancelled')),
  attempts         INTEGER NOT NULL DEFAULT 0,
  outcome          TEXT NOT NULL DEFAULT '',
  e_max            REAL,
  e_max_x          REAL,
  message          TEXT NOT NULL DEFAULT '',
  run_dir          TEXT NOT NULL,
  result_path      TEXT NOT NULL DEFAULT '',
  code_version     TEXT NOT NULL DEFAULT '',
  spec_hash        TEXT NOT NULL DEFAULT '',
  host             TEXT NOT NULL DEFAULT '',
  executor_handle  TEXT NOT NULL DEFAULT '',
  started_at       TEXT NOT NULL DEFAULT '',
  ended_at         TEXT NOT NULL DEFAULT '',
  wall_seconds     REAL,
  solver_settings  TEXT NOT NULL DEFAULT '',
  exit_code        INTEGER,
  -- A run is its series and its value: a resumed search asks for the same
  -- value again and must find this row, never make a second one.
  UNIQUE (series_id, value),
  UNIQUE (series_id, seq)
);
CREATE INDEX runs_state ON runs(state);
)SQL";

// Views in the units the paper prints, for status, query and reports.
const char* kV2 = R"SQL(
CREATE VIEW series_view AS
SELECT se.id AS series_id, st.name AS study, se.key AS series, se.kind, se.wall_type,
       se.wall_thickness_m * 1e3 AS wall_mm,
       se.projectile_mass_kg_per_m * 10.0 AS mass_g_cm,
       se.shield_thickness_m * 1e3 AS shield_mm,
       se.velocity_m_per_s * 1e-3 AS velocity_km_s,
       se.variable, se.resolution, se.state,
       se.bracket_safe, se.bracket_fail, se.threshold, se.threshold_uncertainty,
       se.e_max_b * 1e-6 AS e_max_b_MJ_m2,
       se.e_max_b_uncertainty * 1e-6 AS e_max_b_uncertainty_MJ_m2,
       se.e_max_overlap, se.message,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.state = 'completed') AS runs_completed,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.state = 'running') AS runs_running,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.state = 'failed') AS runs_failed
FROM series se JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0;

CREATE VIEW runs_view AS
SELECT r.id AS run_id, st.name AS study, se.key AS series, se.wall_type,
       se.variable, r.value, r.seq, r.state, r.attempts, r.outcome,
       r.e_max * 1e-6 AS e_max_MJ_m2, r.e_max_x * 1e3 AS e_max_x_mm,
       r.wall_seconds, r.message, r.result_path, r.host, r.started_at, r.ended_at,
       r.code_version, r.spec_hash
FROM runs r JOIN series se ON se.id = r.series_id JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0;

CREATE VIEW limits_view AS
SELECT st.name AS study, se.key AS series, se.wall_type,
       se.wall_thickness_m * 1e3 AS wall_mm,
       se.projectile_mass_kg_per_m * 10.0 AS mass_g_cm,
       se.shield_thickness_m * 1e3 AS shield_mm,
       se.velocity_m_per_s * 1e-3 AS velocity_km_s,
       se.variable, se.state,
       se.threshold * (CASE se.variable WHEN 'velocity' THEN 1e-3
                       WHEN 'projectile_mass' THEN 10.0 ELSE 1e3 END) AS threshold_display,
       se.threshold_uncertainty * (CASE se.variable WHEN 'velocity' THEN 1e-3
                       WHEN 'projectile_mass' THEN 10.0 ELSE 1e3 END) AS threshold_uncertainty_display,
       CASE se.variable WHEN 'velocity' THEN 'km/s' WHEN 'projectile_mass' THEN 'g/cm'
                        ELSE 'mm' END AS threshold_unit,
       se.e_max_b * 1e-6 AS e_max_b_MJ_m2,
       se.e_max_b_uncertainty * 1e-6 AS e_max_b_uncertainty_MJ_m2,
       se.e_max_overlap, se.message
FROM series se JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0 AND se.kind = 'threshold';
)SQL";

// Î_max per run (NULL where a result did not record it, never 0) and why the
// run ended; Î_max,b per series beside Ê_max,b; resolution check runs: a run
// with a non-empty check_resolution reruns a value of its series at that
// finer preset and never enters the series' search. The runs table is
// rebuilt for its new uniqueness (a value once per series and preset); the
// views are made again with the new columns.
const char* kV3 = R"SQL(
DROP VIEW series_view;
DROP VIEW runs_view;
DROP VIEW limits_view;

CREATE TABLE runs_v3 (
  id               INTEGER PRIMARY KEY,
  series_id        INTEGER NOT NULL REFERENCES series(id),
  seq              INTEGER NOT NULL,
  value            REAL NOT NULL,
  state            TEXT NOT NULL DEFAULT 'pending'
                   CHECK (state IN ('pending', 'running', 'completed', 'failed', 'cancelled')),
  attempts         INTEGER NOT NULL DEFAULT 0,
  outcome          TEXT NOT NULL DEFAULT '',
  e_max            REAL,
  e_max_x          REAL,
  message          TEXT NOT NULL DEFAULT '',
  run_dir          TEXT NOT NULL,
  result_path      TEXT NOT NULL DEFAULT '',
  code_version     TEXT NOT NULL DEFAULT '',
  spec_hash        TEXT NOT NULL DEFAULT '',
  host             TEXT NOT NULL DEFAULT '',
  executor_handle  TEXT NOT NULL DEFAULT '',
  started_at       TEXT NOT NULL DEFAULT '',
  ended_at         TEXT NOT NULL DEFAULT '',
  wall_seconds     REAL,
  solver_settings  TEXT NOT NULL DEFAULT '',
  exit_code        INTEGER,
  i_max            REAL,
  i_max_x          REAL,
  end_reason       TEXT NOT NULL DEFAULT '',
  check_resolution TEXT NOT NULL DEFAULT '',
  UNIQUE (series_id, check_resolution, value),
  UNIQUE (series_id, seq)
);
INSERT INTO runs_v3 (id, series_id, seq, value, state, attempts, outcome, e_max, e_max_x, message,
                     run_dir, result_path, code_version, spec_hash, host, executor_handle,
                     started_at, ended_at, wall_seconds, solver_settings, exit_code)
SELECT id, series_id, seq, value, state, attempts, outcome, e_max, e_max_x, message,
       run_dir, result_path, code_version, spec_hash, host, executor_handle,
       started_at, ended_at, wall_seconds, solver_settings, exit_code
FROM runs;
DROP TABLE runs;
ALTER TABLE runs_v3 RENAME TO runs;
CREATE INDEX runs_state ON runs(state);

ALTER TABLE series ADD COLUMN i_max_b REAL;
ALTER TABLE series ADD COLUMN i_max_b_uncertainty REAL;
ALTER TABLE series ADD COLUMN i_max_overlap INTEGER NOT NULL DEFAULT 0;

-- Ê in MJ/m², Î in kN s/m²; the run counts are of the series' own runs.
CREATE VIEW series_view AS
SELECT se.id AS series_id, st.name AS study, se.key AS series, se.kind, se.wall_type,
       se.wall_thickness_m * 1e3 AS wall_mm,
       se.projectile_mass_kg_per_m * 10.0 AS mass_g_cm,
       se.shield_thickness_m * 1e3 AS shield_mm,
       se.velocity_m_per_s * 1e-3 AS velocity_km_s,
       se.variable, se.resolution, se.state,
       se.bracket_safe, se.bracket_fail, se.threshold, se.threshold_uncertainty,
       se.e_max_b * 1e-6 AS e_max_b_MJ_m2,
       se.e_max_b_uncertainty * 1e-6 AS e_max_b_uncertainty_MJ_m2,
       se.e_max_overlap,
       se.i_max_b * 1e-3 AS i_max_b_kN_s_m2,
       se.i_max_b_uncertainty * 1e-3 AS i_max_b_uncertainty_kN_s_m2,
       se.i_max_overlap, se.message,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.check_resolution = ''
          AND r.state = 'completed') AS runs_completed,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.check_resolution = ''
          AND r.state = 'running') AS runs_running,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.check_resolution = ''
          AND r.state = 'failed') AS runs_failed,
       (SELECT count(*) FROM runs r WHERE r.series_id = se.id AND r.check_resolution != ''
          AND r.state = 'completed') AS check_runs_completed
FROM series se JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0;

CREATE VIEW runs_view AS
SELECT r.id AS run_id, st.name AS study, se.key AS series, se.wall_type,
       se.variable, r.value, r.seq, r.state, r.attempts, r.outcome,
       r.e_max * 1e-6 AS e_max_MJ_m2, r.e_max_x * 1e3 AS e_max_x_mm,
       r.i_max * 1e-3 AS i_max_kN_s_m2, r.i_max_x * 1e3 AS i_max_x_mm, r.end_reason,
       r.wall_seconds, r.message, r.result_path, r.host, r.started_at, r.ended_at,
       r.code_version, r.spec_hash
FROM runs r JOIN series se ON se.id = r.series_id JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0 AND r.check_resolution = '';

CREATE VIEW limits_view AS
SELECT st.name AS study, se.key AS series, se.wall_type,
       se.wall_thickness_m * 1e3 AS wall_mm,
       se.projectile_mass_kg_per_m * 10.0 AS mass_g_cm,
       se.shield_thickness_m * 1e3 AS shield_mm,
       se.velocity_m_per_s * 1e-3 AS velocity_km_s,
       se.variable, se.state,
       se.threshold * (CASE se.variable WHEN 'velocity' THEN 1e-3
                       WHEN 'projectile_mass' THEN 10.0 ELSE 1e3 END) AS threshold_display,
       se.threshold_uncertainty * (CASE se.variable WHEN 'velocity' THEN 1e-3
                       WHEN 'projectile_mass' THEN 10.0 ELSE 1e3 END) AS threshold_uncertainty_display,
       CASE se.variable WHEN 'velocity' THEN 'km/s' WHEN 'projectile_mass' THEN 'g/cm'
                        ELSE 'mm' END AS threshold_unit,
       se.e_max_b * 1e-6 AS e_max_b_MJ_m2,
       se.e_max_b_uncertainty * 1e-6 AS e_max_b_uncertainty_MJ_m2,
       se.e_max_overlap,
       se.i_max_b * 1e-3 AS i_max_b_kN_s_m2,
       se.i_max_b_uncertainty * 1e-3 AS i_max_b_uncertainty_kN_s_m2,
       se.i_max_overlap, se.message
FROM series se JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0 AND se.kind = 'threshold';

-- Each check run beside the series' own run at the same value.
CREATE VIEW checks_view AS
SELECT c.id AS run_id, st.name AS study, se.id AS series_id, se.key AS series, se.variable,
       c.value, se.resolution AS series_resolution, c.check_resolution, c.state, c.attempts,
       o.outcome AS series_outcome, c.outcome AS check_outcome,
       o.e_max * 1e-6 AS series_e_max_MJ_m2, c.e_max * 1e-6 AS check_e_max_MJ_m2,
       o.i_max * 1e-3 AS series_i_max_kN_s_m2, c.i_max * 1e-3 AS check_i_max_kN_s_m2,
       c.end_reason, c.wall_seconds, c.message, c.result_path, c.started_at, c.ended_at
FROM runs c JOIN series se ON se.id = c.series_id JOIN studies st ON st.id = se.study_id
LEFT JOIN runs o ON o.series_id = c.series_id AND o.value = c.value AND o.check_resolution = ''
WHERE st.archived = 0 AND c.check_resolution != '';
)SQL";

// A series may search or sweep any scenario key (docs/studies.md "Any key as
// a variable"): the unit it is shown in and the side on which failure lies
// are stored with it, and limits_view shows thresholds in that unit.
const char* kV4 = R"SQL(
ALTER TABLE series ADD COLUMN variable_unit TEXT NOT NULL DEFAULT '';
ALTER TABLE series ADD COLUMN variable_unit_si REAL NOT NULL DEFAULT 1;
ALTER TABLE series ADD COLUMN failure_side TEXT NOT NULL DEFAULT 'above'
  CHECK (failure_side IN ('above', 'below'));
UPDATE series SET variable_unit = 'km/s', variable_unit_si = 1e3 WHERE variable = 'velocity';
UPDATE series SET variable_unit = 'g/cm', variable_unit_si = 0.1 WHERE variable = 'projectile_mass';
UPDATE series SET variable_unit = 'mm', variable_unit_si = 1e-3, failure_side = 'below'
  WHERE variable IN ('shield_thickness', 'wall_thickness');

DROP VIEW limits_view;
CREATE VIEW limits_view AS
SELECT st.name AS study, se.key AS series, se.wall_type,
       se.wall_thickness_m * 1e3 AS wall_mm,
       se.projectile_mass_kg_per_m * 10.0 AS mass_g_cm,
       se.shield_thickness_m * 1e3 AS shield_mm,
       se.velocity_m_per_s * 1e-3 AS velocity_km_s,
       se.variable, se.state,
       se.threshold / se.variable_unit_si AS threshold_display,
       se.threshold_uncertainty / se.variable_unit_si AS threshold_uncertainty_display,
       se.variable_unit AS threshold_unit,
       se.e_max_b * 1e-6 AS e_max_b_MJ_m2,
       se.e_max_b_uncertainty * 1e-6 AS e_max_b_uncertainty_MJ_m2,
       se.e_max_overlap,
       se.i_max_b * 1e-3 AS i_max_b_kN_s_m2,
       se.i_max_b_uncertainty * 1e-3 AS i_max_b_uncertainty_kN_s_m2,
       se.i_max_overlap, se.message
FROM series se JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0 AND se.kind = 'threshold';
)SQL";

// A run already computed is not computed again (docs/studies.md "Runs
// already computed"): each run keeps the fingerprint of its inputs, and a
// run whose result was taken from an earlier one names it.
const char* kV5 = R"SQL(
ALTER TABLE runs ADD COLUMN fingerprint TEXT NOT NULL DEFAULT '';
ALTER TABLE runs ADD COLUMN reused_from INTEGER;
CREATE INDEX runs_fingerprint ON runs(fingerprint) WHERE fingerprint != '';

DROP VIEW runs_view;
CREATE VIEW runs_view AS
SELECT r.id AS run_id, st.name AS study, se.key AS series, se.wall_type,
       se.variable, r.value, r.seq, r.state, r.attempts, r.outcome,
       r.e_max * 1e-6 AS e_max_MJ_m2, r.e_max_x * 1e3 AS e_max_x_mm,
       r.i_max * 1e-3 AS i_max_kN_s_m2, r.i_max_x * 1e3 AS i_max_x_mm, r.end_reason,
       r.wall_seconds, r.message, r.result_path, r.host, r.started_at, r.ended_at,
       r.code_version, r.spec_hash, r.reused_from, r.fingerprint
FROM runs r JOIN series se ON se.id = r.series_id JOIN studies st ON st.id = se.study_id
WHERE st.archived = 0 AND r.check_resolution = '';
)SQL";

const std::vector<Migration> kMigrations = {
    {1, "studies, series and runs", kV1},
    {2, "series_view, runs_view and limits_view in display units", kV2},
    {3, "Î_max per run and Î_max,b per series, end reasons, resolution check runs, checks_view", kV3},
    {4, "any scenario key as a series variable: its display unit and failure side", kV4},
    {5, "each run's input fingerprint, and the run a reused result came from", kV5},
};
}  // namespace

const std::vector<Migration>& migrations() { return kMigrations; }
int latest_schema_version() { return kMigrations.back().version; }

}  // namespace whipple::db
