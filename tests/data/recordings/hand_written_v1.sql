-- A recording written by hand to docs/recording-format.md (schema version 1), turned into a file by
-- the sqlite3 command-line tool in the CLI tests: `needlesteer-cli replay` must summarise it.
-- Three commands 10.6 ms apart; the tip error after the last is 0.42 mm; two frames of a video file;
-- the session ends "reached" at t = 0.04 s.
BEGIN;
CREATE TABLE schema_info (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO schema_info VALUES ('format', 'needlesteer-recording'), ('schema_version', '1');
CREATE TABLE session (id INTEGER PRIMARY KEY CHECK (id = 1), started_utc TEXT NOT NULL,
  started_unix_ns INTEGER NOT NULL, clock TEXT NOT NULL, scenario_json TEXT NOT NULL,
  parameters_json TEXT NOT NULL, software_json TEXT NOT NULL);
INSERT INTO session VALUES (1, '2026-12-13T04:30:00.000Z', 1796963400000000000, 'steady_clock',
  '{"name":"paper"}', '{}', '{"needlesteer":"hand-written"}');
CREATE TABLE robot_commands (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  x REAL, y REAL, z REAL, qw REAL, qx REAL, qy REAL, qz REAL, dx REAL NOT NULL, dy REAL NOT NULL,
  dz REAL NOT NULL, rx REAL NOT NULL, ry REAL NOT NULL, rz REAL NOT NULL);
INSERT INTO robot_commands VALUES
  (0, 0.0106, 0, 0.0, 0.030, 0.005, 1, 0, 0, 0, 0.0002, 0, 0, 0, 0, 0),
  (1, 0.0212, 1, 0.0002, 0.030, 0.005, 1, 0, 0, 0, 0.0002, 0.00001, 0, 0, 0, 0.001),
  (2, 0.0318, 2, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0.0002, 0.00002, 0, 0, 0, 0.001);
CREATE TABLE robot_poses (seq INTEGER PRIMARY KEY, t REAL NOT NULL, source TEXT NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL,
  qz REAL NOT NULL);
INSERT INTO robot_poses VALUES (0, 0.015, 'robot', 0.0001, 0.030, 0.005, 1, 0, 0, 0);
CREATE TABLE observations (seq INTEGER PRIMARY KEY, t REAL NOT NULL, markers INTEGER NOT NULL);
CREATE TABLE observation_markers (seq INTEGER NOT NULL REFERENCES observations (seq), marker INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, PRIMARY KEY (seq, marker));
INSERT INTO observations VALUES (0, 0.020, 2);
INSERT INTO observation_markers VALUES (0, 0, 0.010, 0.010, 0.005), (0, 1, 0.020, 0.010, 0.005);
CREATE TABLE controller_states (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  status TEXT NOT NULL, c REAL NOT NULL, e BLOB, j BLOB, dx REAL NOT NULL, dy REAL NOT NULL, dz REAL NOT NULL,
  rx REAL NOT NULL, ry REAL NOT NULL, rz REAL NOT NULL, tip_error REAL NOT NULL, depth REAL NOT NULL);
INSERT INTO controller_states VALUES
  (0, 0.0106, 0, 'progressing', 0.01, NULL, NULL, 0.0002, 0, 0, 0, 0, 0, 0.00031, 0.0002),
  (1, 0.0212, 1, 'progressing', 0.02, NULL, NULL, 0.0002, 0.00001, 0, 0, 0, 0.001, 0.00038, 0.0004),
  (2, 0.0318, 2, 'progressing', 0.03, NULL, NULL, 0.0002, 0.00002, 0, 0, 0, 0.001, 0.00042, 0.0006);
CREATE TABLE simulation_states (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  encoding TEXT NOT NULL, needle_nodes INTEGER NOT NULL, needle BLOB, tissue_nodes INTEGER NOT NULL, tissue BLOB);
CREATE TABLE events (seq INTEGER PRIMARY KEY, t REAL NOT NULL, kind TEXT NOT NULL, message TEXT NOT NULL);
INSERT INTO events VALUES (0, 0.0, 'state', 'inserting'), (1, 0.040, 'status', 'reached');
CREATE TABLE video_frames (seq INTEGER PRIMARY KEY, t REAL NOT NULL, camera TEXT NOT NULL,
  frame_index INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL, jpeg BLOB, video_path TEXT);
INSERT INTO video_frames VALUES (0, 0.000, 'top', 0, 0, 0, NULL, 'top.avi'), (1, 0.0333, 'top', 1, 0, 0, NULL, 'top.avi');
PRAGMA user_version = 1;
COMMIT;
