# The bad-input corpus: each malformed input, the trifuse command it goes through ({input}: its
# path, for a dataset the overlay applied to a copy of tests/data/fixture; {tmp}: a fresh
# directory; a name with _ok_ is a sound file that an entry breaks: its --set, or a config that
# uses it where it does not belong), and the substrings the error output must hold (the file, and the line or key).
# tests/data/bad_inputs_test.cpp runs them all and also requires a non-zero exit without a crash.
# `needs: learned` / `needs: geometry`: the entry names an estimator of that layer, and is skipped
# in a build without it (-DTRIFUSE_WITH_TORCH=OFF, -DTRIFUSE_BUILD_GEOMETRY=OFF).

# --- datasets: `trifuse dataset check` -------------------------------------------------------
- input: datasets/acoustic_bad_header
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:1:", "header 't_s,sensor,range'"]
- input: datasets/acoustic_empty
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv: empty file"]
- input: datasets/acoustic_extra_field
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:13:", "expected 3 fields, got 4"]
- input: datasets/acoustic_missing
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv: missing file"]
- input: datasets/acoustic_nan_time
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:4:", "timestamps must be finite"]
- input: datasets/acoustic_negative_range
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:10:", "column 'range_m'", "is not a range"]
- input: datasets/acoustic_sensor_out_of_range
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:8:", "sensor 7 is out of range", "4 rangers"]
- input: datasets/acoustic_time_backwards
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:12:", "t_s decreases", "at line 11"]
- input: datasets/acoustic_truncated
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:82:", "truncated"]
- input: datasets/acoustic_unparsable_range
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/acoustic.csv:6:", "column 'range_m'", "cannot parse '1.2.3'"]
- input: datasets/case_yaml_bad_direction
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:7:", "truth.direction:", "one of {L, S, R}", "'X'"]
- input: datasets/case_yaml_id_mismatch
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:2:", "id:", "'c9'", "does not match the case directory"]
- input: datasets/case_yaml_missing
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml: missing file"]
- input: datasets/case_yaml_missing_key
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:28:", "pressure.still_rows: missing key"]
- input: datasets/case_yaml_negative_rows
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:26:", "acoustic.rows:", "non-negative integer"]
- input: datasets/case_yaml_syntax_error
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:19:", "YAML syntax error"]
- input: datasets/case_yaml_unknown_key
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:31:", "colour: unknown key"]
- input: datasets/case_yaml_wrong_type
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/case.yaml:4:", "truth.x_m:", "got 'left'"]
- input: datasets/dataset_yaml_bad_case_id
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:96:", "cases[0]", "'../c0' is not a valid case id"]
- input: datasets/dataset_yaml_bad_format
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:2:", "format: must be trifuse.dataset/1"]
- input: datasets/dataset_yaml_bad_jpeg_quality
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:94:", "images.jpeg_quality", "got 101"]
- input: datasets/dataset_yaml_missing
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml: missing file"]
- input: datasets/dataset_yaml_missing_case
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c1: missing case directory"]
- input: datasets/dataset_yaml_rig_invalid
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:33:", "rig.rangers[0].max_range_m"]
- input: datasets/dataset_yaml_rig_wrong_type
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:12:", "rig.camera.intrinsics.width_px", "got 'wide'"]
- input: datasets/dataset_yaml_seed_negative
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:4:", "seed:", "got '-7'"]
- input: datasets/dataset_yaml_truncated
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml: cases: missing", "truncated"]
- input: datasets/dataset_yaml_unknown_key
  args: ["dataset", "check", "{input}"]
  expect: ["dataset.yaml:5:", "sead: unknown key"]
- input: datasets/frames_corrupt_image
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/camera/000001_right.jpg: image does not decode", "frames.csv:3"]
- input: datasets/frames_index_gap
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/frames.csv:4:", "column 'index': 3, expected 2"]
- input: datasets/frames_missing_image
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/camera/000002_left.jpg: missing file", "frames.csv:4"]
- input: datasets/frames_nan_time
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/frames.csv:5:", "timestamps must be finite"]
- input: datasets/frames_path_escapes_case
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/frames.csv:3:", "column 'left'", "not a path inside the case directory"]
- input: datasets/pressure_bad_number
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv:31:", "column 'p4_pa'", "cannot parse '103.5k'"]
- input: datasets/pressure_bad_still_flag
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv:16:", "column 'still'"]
- input: datasets/pressure_eight_ports
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv:1:", "(10 columns)", "the rig has 9 pressure ports"]
- input: datasets/pressure_infinite
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv:26:", "column 'p2_pa'", "inf is not a pressure"]
- input: datasets/pressure_rows_missing
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv: has 36 rows", "case.yaml:28 declares 41"]
- input: datasets/pressure_short_row
  args: ["dataset", "check", "{input}"]
  expect: ["cases/c0/pressure.csv:21:", "expected 11 fields, got 6"]

# --- sim configs and their rigs: `trifuse simulate --print-config` ------------------------------
- input: configs/sim_invalid_value.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_invalid_value.yaml:3:13:", "camera.width_px", "got -5"]
- input: configs/sim_not_a_mapping.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_not_a_mapping.yaml:1:1:", "expected a mapping"]
- input: configs/sim_rig_bad_ranger.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_rig_bad_ranger.yaml:5:23:", "rig.rangers[0].half_angle_deg"]
- input: configs/sim_rig_complex_key.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_rig_complex_key.yaml:4:5:", "rig: a key must be a plain name"]
- input: configs/sim_rig_unknown_key.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_rig_unknown_key.yaml:5:7:", "rig.pressure_ports[0].facing: unknown key"]
- input: configs/sim_rig_wrong_type.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_rig_wrong_type.yaml:3:12:", "rig.rangers: expected a sequence"]
- input: configs/sim_seed_negative.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_seed_negative.yaml:1:7:", "seed:"]
- input: configs/sim_syntax_error.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_syntax_error.yaml:5:", "YAML syntax error"]
- input: configs/sim_unknown_key.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_unknown_key.yaml:4:3:", "camera.widht_px: unknown key", "did you mean 'width_px'"]
- input: configs/sim_unknown_preset.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_unknown_preset.yaml:3:11:", "water.preset: unknown preset 'lake'"]
- input: configs/sim_wrong_type.yaml
  args: ["simulate", "{input}", "--print-config"]
  expect: ["sim_wrong_type.yaml:3:13:", "camera.width_px: expected an integer"]

# --- --set overrides on a sound config -------------------------------------------------------
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "camera.nope=1", "--print-config"]
  expect: ["--set", "camera.nope: unknown key"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "camera.width_px", "--print-config"]
  expect: ["--set camera.width_px: expected dotted.key=value"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "camera.width_px=wide", "--print-config"]
  expect: ["--set", "camera.width_px: expected an integer"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "seed.x=1", "--print-config"]
  expect: ["--set seed.x=1", "'seed' is a scalar"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "rig.rangers[99999999999999999999].yaw_deg=1", "--print-config"]
  expect: ["--set rig.rangers[99999999999999999999].yaw_deg=1", "out of range"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "rig.rangers[9].yaw_deg=1", "--print-config"]
  expect: ["--set rig.rangers[9].yaw_deg=1", "index 9 out of range", "(size 4)"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "camera.width_px=[64", "--print-config"]
  expect: ["--set camera.width_px", "YAML syntax error"]
- input: configs/sim_ok_for_set.yaml
  args: ["simulate", "{input}", "--set", "camera.width_px=3", "--print-config"]
  expect: ["--set camera.width_px=3", "camera.width_px: must be in"]

# --- experiment configs: `trifuse bench` (--print-config, or a run that must stop before work) --
- input: configs/bench_unknown_key.yaml
  args: ["bench", "{input}", "--print-config"]
  expect: ["bench_unknown_key.yaml:7:1:", "protocol: unknown key (did you mean 'protocols'?)"]
- input: configs/bench_ok_for_set.yaml
  args: ["bench", "{input}", "--set", "threads=-1", "--print-config"]
  expect: ["--set threads=-1", "threads: must be >= 0"]
- input: configs/bench_estimator_bad_option.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  needs: geometry
  expect: ["bench_estimator_bad_option.yaml:9:16:", "estimators[0].max_age_s", "got 'soon'"]
- input: configs/bench_estimator_unknown_option.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  needs: geometry
  expect: ["bench_estimator_unknown_option.yaml:9:5:", "estimators[0].max_age_sec: unknown key", "did you mean 'max_age_s'?"]
- input: configs/bench_members_same_name.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  needs: geometry
  expect: ["bench_members_same_name.yaml:11:9:", "estimators[0].members[1]", "member name 'acoustic_trilateration' is used by members[0] too"]
- input: configs/bench_missing_sim_config.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  needs: geometry
  expect: ["bench_missing_sim_config.yaml", "datasets.quick.simulate", "no_such_sim.yaml"]
- input: configs/bench_unknown_estimator.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["bench_unknown_estimator.yaml", "estimators[0].type", "unknown estimator type 'sonar_magic'"]
# A saved estimator ({file: ...}, written by trifuse fit) that is missing, given other keys, or
# hand-edited into a calibration that does not fit its options.
- input: configs/bench_saved_missing.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["bench_saved_missing.yaml:8:", "estimators[0].file", "no_such_saved_estimator.yaml: cannot open file"]
- input: configs/bench_saved_extra_key.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["bench_saved_extra_key.yaml:8:", "estimators[0].loss: unknown key", "only `file` and `name`"]
- input: configs/bench_saved_bad_calibration.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  needs: geometry
  expect: ["saved_bad_calibration.yaml:9:", "calibration.covariance_scale: must list 3 values"]
- input: configs/saved_bad_calibration.yaml
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["saved_bad_calibration.yaml:3:", "an estimator config", "not an experiment", "{file: "]
- input: configs/bench_saved_bad_calibration.yaml
  args: ["fit", "{input}", "--out", "{tmp}/fitted"]
  needs: geometry
  expect: ["saved_bad_calibration.yaml:9:", "calibration.covariance_scale: must list 3 values"]

# --- checkpoints: `trifuse info --checkpoint`, and a learned_net naming one (`needs: learned`:
# skipped when the CLI was built without the learned layer) -----------------------------------
- input: checkpoints/empty.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/empty.pt: not a readable checkpoint", "the file is empty"]
- input: checkpoints/text.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/text.pt: not a readable checkpoint", "central directory"]
- input: checkpoints/truncated.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/truncated.pt: not a readable checkpoint"]
- input: checkpoints/corrupt_record.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/corrupt_record.pt: not a readable checkpoint", "fails its CRC-32 check"]
- input: checkpoints/corrupt_weights.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/corrupt_weights.pt: not a readable checkpoint", "record archive/data/82 fails its CRC-32 check"]
- input: checkpoints/foreign_archive.pt
  needs: learned
  args: ["info", "--checkpoint", "{input}"]
  expect: ["checkpoints/foreign_archive.pt: not a trifuse checkpoint (no meta/format)"]
- input: configs/bench_checkpoint_other_architecture.yaml
  needs: learned
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["checkpoints/tiny_ok_finished.pt", "NETWORK.md", "input.size_px (32 vs 112)"]
- input: configs/bench_checkpoint_unfinished.yaml
  needs: learned
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["checkpoints/stopped_ok_run.pt", "training did not finish (epoch 1)", "--resume"]
- input: configs/bench_checkpoint_missing.yaml
  needs: learned
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["checkpoints/no_such_checkpoint.pt: no such checkpoint file"]
- input: configs/bench_checkpoint_corrupt_weights.yaml
  needs: learned
  args: ["bench", "{input}", "--out", "{tmp}/out", "--cache", "{tmp}/cache", "--no-figures"]
  expect: ["checkpoints/corrupt_weights.pt: not a readable checkpoint", "record archive/data/82 fails its CRC-32 check"]
