use super::*;

#[test]
fn empty_file_gives_defaults() {
    let cfg = Config::parse("", "test").unwrap();
    assert_eq!(cfg, Config::default());
}

#[test]
fn example_config_loads_and_equals_defaults() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../config/mfnp.example.toml");
    let cfg = Config::load(std::path::Path::new(path)).unwrap();
    assert_eq!(cfg, Config::default(), "the example must show the defaults");
}

#[test]
fn defaults_round_trip_through_toml() {
    let text = Config::default().to_toml();
    assert_eq!(
        Config::parse(&text, "roundtrip").unwrap(),
        Config::default()
    );
}

#[test]
fn unknown_key_names_its_path() {
    let err = Config::parse("[planner]\nrate_hz = 10.0\nspeeed = 1\n", "t").unwrap_err();
    match err {
        ConfigError::Parse { key, reason, .. } => {
            assert_eq!(key, "planner.speeed");
            assert!(reason.contains("unknown field"), "{reason}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn wrong_type_names_its_path() {
    let err = Config::parse("[driver]\nlocal_port = \"x\"\n", "t").unwrap_err();
    assert!(
        matches!(&err, ConfigError::Parse { key, .. } if key == "driver.local_port"),
        "{err}"
    );
}

#[test]
fn bad_values_are_all_reported() {
    let text =
        "[planner]\nrate_hz = -1.0\n[task]\ntarget = \"unicorn\"\n[driver]\nrobot = \"nowhere\"\n";
    let err = Config::parse(text, "t").unwrap_err();
    let ConfigError::Invalid { problems, .. } = err else {
        panic!("{err}")
    };
    let keys = problems.keys();
    for k in ["planner.rate_hz", "task.target", "driver.robot"] {
        assert!(keys.contains(&k), "{k} missing in {keys:?}");
    }
}

#[test]
fn nan_is_rejected() {
    let err = Config::parse("[decider]\nbeta = nan\n", "t").unwrap_err();
    assert!(err.to_string().contains("decider.beta"), "{err}");
}

#[test]
fn every_config_in_the_repo_loads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../config");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "toml") {
            Config::load(&e.path()).unwrap_or_else(|err| panic!("{}: {err}", e.path().display()));
            n += 1;
        }
    }
    assert!(
        n >= 2,
        "expected the example and the real-time configs, found {n}"
    );
}

#[test]
fn usual_floor_targets_must_be_objects_on_one_list() {
    let text = "[decider]\nground_floor_targets = [\"sofa\", \"unicorn\", \"wall\"]\nupper_floor_targets = [\"bed\", \"sofa\"]\n";
    let err = Config::parse(text, "t").unwrap_err();
    let s = err.to_string();
    for want in [
        "\"unicorn\"",
        "\"wall\"",
        "\"sofa\" is in ground_floor_targets too",
    ] {
        assert!(s.contains(want), "{want} missing in {s}");
    }
    let ok = "[decider]\nground_floor_targets = [\"sofa\"]\nupper_floor_targets = [\"bed\", \"tv_monitor\"]\n";
    assert!(Config::parse(ok, "t").is_ok());
}

#[test]
fn glances_must_be_shorter_than_their_period() {
    let err = Config::parse(
        "[decider]\nseek_glance_every_steps = 8\nseek_glance_steps = 8\n",
        "t",
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("decider.seek_glance_steps"),
        "{err}"
    );
    assert!(Config::parse(
        "[decider]\nseek_glance_every_steps = 0\nseek_glance_steps = 8\n",
        "t"
    )
    .is_ok());
}
