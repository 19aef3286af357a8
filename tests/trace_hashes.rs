//! The packing trees' behaviour, pinned: the trace of every status change (and the final root
//! blackboard and placement count) of V1 on seeds 0-2 with both perceptions, of every demo on
//! seed 0 and of V2-V5 on seed 0 (oracle, the paper's low noise) hash to the values in
//! `tests/fixtures/trace_hashes.txt`.
//!
//! A refactoring or a speed-up must leave these byte-identical. A deliberate change of
//! behaviour updates the file in its own commit, which says why and gives the figures before
//! and after: run with `TIGHTPACK_UPDATE_TRACE_HASHES=1` to rewrite it.

use std::fmt::Write as _;
use std::path::PathBuf;

use tightpack::episode::{EpisodeOptions, EpisodeResult, Perception, run_episode_file};
use tightpack_workcell::PerceptionNoise;

/// Far more ticks than any of these episodes needs (they end in 30,000 or fewer).
const MAX_TICKS: u64 = 60_000;

fn path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// 64-bit FNV-1a: a stable hash of the bytes, the same on every platform and build.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// What is pinned of an episode: the trace, the final root blackboard, targets placed.
fn fingerprint(r: &EpisodeResult) -> String {
    let trace = r.trace_jsonl().expect("the trace was recorded");
    let blackboard = serde_json::to_string(&r.blackboard).expect("scalar entries");
    format!(
        "{:016x} {:016x} placed={} ticks={}",
        fnv1a(trace.as_bytes()),
        fnv1a(blackboard.as_bytes()),
        r.metrics.placed.expect("the simulator measures placements"),
        r.ticks
    )
}

/// One pinned episode: its name, tree, scene, seed, perception and pose noise.
type Pinned = (
    String,
    String,
    Option<String>,
    u64,
    Perception,
    PerceptionNoise,
);

/// The episodes pinned.
fn episodes() -> Vec<Pinned> {
    let mut list = Vec::new();
    for perception in [Perception::Sensed, Perception::Oracle] {
        for seed in 0..3 {
            list.push((
                format!("v1_full/{}/seed{seed}", perception.name()),
                "trees/v1_full.yaml".to_string(),
                None,
                seed,
                perception,
                PerceptionNoise::NONE,
            ));
        }
    }
    for demo in [
        "heterogeneous",
        "multi_layer",
        "narrow_face",
        "no_clearance",
        "toothpaste",
    ] {
        list.push((
            format!("{demo}/sensed/seed0"),
            format!("trees/demos/{demo}.yaml"),
            Some(format!("assets/scenes/{demo}.yaml")),
            0,
            Perception::Sensed,
            PerceptionNoise::NONE,
        ));
    }
    for variant in [
        "v2_no_correction",
        "v3_no_push",
        "v4_no_topple",
        "v5_baseline",
    ] {
        list.push((
            format!("{variant}/oracle/low/seed0"),
            format!("trees/{variant}.yaml"),
            None,
            0,
            Perception::Oracle,
            PerceptionNoise::LOW,
        ));
    }
    list
}

#[test]
fn the_packing_trees_behave_exactly_as_pinned() {
    let fixture = path("tests/fixtures/trace_hashes.txt");
    let mut measured = String::new();
    for (name, tree, scene, seed, perception, noise) in episodes() {
        let mut options = EpisodeOptions::new(path(&tree))
            .seed(seed)
            .perception(perception)
            .noise(noise)
            .max_ticks(MAX_TICKS)
            .record_trace(true);
        if let Some(scene) = scene {
            options = options.scene_file(path(&scene));
        }
        let r = run_episode_file(&options).unwrap_or_else(|e| panic!("{name}: {e}"));
        writeln!(measured, "{name} {}", fingerprint(&r)).expect("a String");
    }
    if std::env::var_os("TIGHTPACK_UPDATE_TRACE_HASHES").is_some() {
        std::fs::write(&fixture, &measured).expect("the fixture is writable");
        return;
    }
    let pinned = std::fs::read_to_string(&fixture).expect("tests/fixtures/trace_hashes.txt");
    let differing: Vec<String> = pinned
        .lines()
        .zip(measured.lines())
        .filter(|(p, m)| p != m)
        .map(|(p, m)| format!("  pinned   {p}\n  measured {m}"))
        .collect();
    assert!(
        differing.is_empty() && pinned.lines().count() == measured.lines().count(),
        "the packing trees behave differently (rerun with TIGHTPACK_UPDATE_TRACE_HASHES=1 only \
         for a deliberate change):\n{}\nmeasured:\n{measured}",
        differing.join("\n")
    );
}
