//! Every default `--help` shows is the value the code uses: each shown default is read back
//! from the help text and compared with the code's constant or default configuration.

use nhfork::bench::{
    BenchConfig, DEFAULT_COUNTS, DEFAULT_MIN_STEPS, DEFAULT_ROUNDS, DEFAULT_SCALE_ROUNDS,
    DEFAULT_STEPS,
};
use nhfork::cli::{PAPER_FILE, RESULTS_DIR, RESULTS_SCENE, RESULTS_WALLS};
use nhfork::sweep::SweepConfig;

/// The help of `nhfork <args> --help`, which must succeed.
fn help(args: &[&str]) -> String {
    let mut all = args.to_vec();
    all.push("--help");
    let dir = super::temp_dir(&format!("help-{}", args.join("-")));
    let o = super::nhfork(&all, &dir);
    assert_eq!(o.status.code(), Some(0), "{}", super::text(&o));
    String::from_utf8(o.stdout).unwrap()
}

/// Each `[default: …]` shown, with the first word of its line (the option or argument).
fn shown_defaults(help: &str) -> Vec<(String, String)> {
    help.lines()
        .filter_map(|line| {
            let (_, rest) = line.split_once("[default: ")?;
            let (value, _) = rest.split_once(']')?;
            let name = line.split_whitespace().next()?.trim_end_matches(',');
            Some((name.to_string(), value.to_string()))
        })
        .collect()
}

/// A list of steps as `--dts` takes them, read back as numbers.
fn steps(text: &str) -> Vec<f64> {
    text.split(',')
        .map(|s| match s.split_once('/') {
            Some((a, b)) => a.parse::<f64>().unwrap() / b.parse::<f64>().unwrap(),
            None => s.parse().unwrap(),
        })
        .collect()
}

fn list(counts: &[usize]) -> String {
    let shown: Vec<String> = counts.iter().map(usize::to_string).collect();
    shown.join(",")
}

#[test]
fn bench_help_shows_the_benchs_own_defaults() {
    let text = help(&["bench"]);
    let shown = shown_defaults(&text);
    let expected = [
        ("--samples", DEFAULT_ROUNDS.to_string()),
        ("--scale-samples", DEFAULT_SCALE_ROUNDS.to_string()),
        ("--steps", DEFAULT_STEPS.to_string()),
        ("--counts", list(DEFAULT_COUNTS)),
    ];
    let expected: Vec<(String, String)> = expected.map(|(n, v)| (n.to_string(), v)).into();
    assert_eq!(shown, expected, "{text}");
    // The configuration the bench runs with is the one the help describes.
    let config = BenchConfig::default();
    let used = (
        config.rounds,
        config.scale_rounds,
        config.steps,
        config.min_steps,
    );
    assert_eq!(
        used,
        (
            DEFAULT_ROUNDS,
            DEFAULT_SCALE_ROUNDS,
            DEFAULT_STEPS,
            DEFAULT_MIN_STEPS
        )
    );
    assert_eq!(config.counts, DEFAULT_COUNTS);
    assert!(
        text.contains(&format!("max({DEFAULT_MIN_STEPS}, S / N)")),
        "{text}"
    );
    let quick = BenchConfig::quick();
    let forks = format!("{} and {} forks", quick.counts[0], quick.counts[1]);
    assert_eq!(quick.counts.len(), 2);
    let short = format!("{} rounds of {} steps, {forks}", quick.rounds, quick.steps);
    assert!(text.contains(&short), "{text}");
}

#[test]
fn bench_help_gives_the_yards_own_size_steps_and_rounds() {
    let text = help(&["bench"]);
    let c = nhfork::bench::yard::YardConfig::default();
    let size = format!(
        "{} vehicles on knife edges and {} boxes",
        c.vehicles(),
        c.boxes()
    );
    let run = format!("dt = 1/{:.0}, {} steps", 1.0 / c.dt, c.steps);
    let rounds = format!("({} rounds unless --samples", c.rounds);
    for shown in [size, run, rounds] {
        assert!(text.contains(&shown), "{shown}: {text}");
    }
    // The size the issue asks for.
    assert_eq!((c.vehicles(), c.boxes(), c.steps), (100, 1000, 600));
}

#[test]
fn the_command_list_gives_the_benchs_default_world_sizes() {
    let text = help(&[]);
    let (smallest, largest) = (DEFAULT_COUNTS[0], DEFAULT_COUNTS[DEFAULT_COUNTS.len() - 1]);
    let sizes = format!("with {smallest} to {largest} forks");
    assert!(text.contains(&sizes), "{text}");
    let line = format!("nhfork run {PAPER_FILE} --rrd nhfork-paper.rrd");
    assert!(text.contains(&line), "{text}");
    assert!(text.contains(&format!("(default {RESULTS_DIR})")), "{text}");
}

#[test]
fn stability_help_shows_the_maps_own_defaults() {
    let text = help(&["stability"]);
    let shown = shown_defaults(&text);
    let names: Vec<&str> = shown.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["[FILES]...", "--dts", "--methods", "--threshold", "--jobs"],
        "{text}"
    );
    let dir = nhfork::cli::stability::DEFAULT_DIR;
    assert_eq!(shown[0].1, format!("every {dir}/*.toml"));
    assert_eq!(steps(&shown[1].1), nhfork::stability::default_dts());
    let threshold: f64 = shown[3].1.parse().unwrap();
    let used = nhfork::stability::Thresholds::default();
    assert_eq!(used, nhfork::stability::Thresholds::uniform(threshold));
}

#[test]
fn sweep_help_shows_the_sweeps_own_defaults() {
    let text = help(&["sweep"]);
    let shown = shown_defaults(&text);
    let names: Vec<&str> = shown.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["--dts", "--methods", "--min-time"], "{text}");
    let config = SweepConfig::default();
    assert_eq!(steps(&shown[0].1), config.dts);
    let seconds: f64 = shown[2].1.parse().unwrap();
    assert_eq!(seconds, config.min_time.as_secs_f64());
    let (first, last) = (
        config.tolerances[0],
        config.tolerances[config.tolerances.len() - 1],
    );
    let range = format!("rtol = atol = {first:e} … {last:e}");
    assert!(text.contains(&range), "{text}");
}

#[test]
fn results_help_shows_the_folders_and_scenes_it_uses() {
    let text = help(&["results"]);
    let expected = [
        ("--dir", RESULTS_DIR),
        ("--scene", RESULTS_SCENE),
        ("--walls", RESULTS_WALLS),
    ];
    let expected: Vec<(String, String)> =
        expected.map(|(n, v)| (n.to_string(), v.to_string())).into();
    assert_eq!(shown_defaults(&text), expected, "{text}");
}

#[test]
fn run_and_claims_show_no_default() {
    for sub in ["run", "claims"] {
        let text = help(&[sub]);
        assert_eq!(shown_defaults(&text), vec![], "{text}");
    }
}
