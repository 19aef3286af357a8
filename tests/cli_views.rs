//! `tightpack draw`, `tightpack export --xml`, `tightpack run --btlog` and the `--monitor`
//! flags' usage errors, from outside.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::process::Command;

use quick_xml::Reader;
use quick_xml::events::Event;
use tightpack_bt::interchange::Btlog;

fn tightpack() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tightpack"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// A fresh directory per test.
fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("tightpack-cli-views-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn run_ok(args: &[&str]) -> String {
    let out = tightpack().args(args).output().expect("run tightpack");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Every element with its attributes.
fn elements(xml: &str) -> Vec<(String, BTreeMap<String, String>)> {
    let mut reader = Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attributes = e
                    .attributes()
                    .map(|a| {
                        let a = a.expect("attribute");
                        (
                            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                            a.unescape_value().expect("value").into_owned(),
                        )
                    })
                    .collect();
                out.push((
                    String::from_utf8_lossy(e.name().as_ref()).into_owned(),
                    attributes,
                ));
            }
            _ => {}
        }
    }
    out
}

/// The node boxes of an SVG drawing: element id → (x, y, width, height).
fn node_boxes(svg: &str) -> Vec<(String, [f64; 4])> {
    let all = elements(svg);
    let mut out = Vec::new();
    for (i, (name, attributes)) in all.iter().enumerate() {
        if name != "g"
            || !attributes
                .get("class")
                .is_some_and(|c| c.starts_with("node "))
        {
            continue;
        }
        let id = attributes["id"].clone();
        let (_, body) = all[i + 1..]
            .iter()
            .find(|(n, a)| {
                (n == "rect" || n == "polygon")
                    && a.get("class").map(String::as_str) == Some("body")
            })
            .expect("a node has a body");
        let rect = if let Some(points) = body.get("points") {
            let xy: Vec<(f64, f64)> = points
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect();
            let (x0, x1) = xy
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
            let (y0, y1) = xy
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
            [x0, y0, x1 - x0, y1 - y0]
        } else {
            let n = |k: &str| body[k].parse::<f64>().expect("number");
            [n("x"), n("y"), n("width"), n("height")]
        };
        out.push((id, rect));
    }
    out
}

fn assert_no_overlaps(boxes: &[(String, [f64; 4])]) {
    for (i, (a, ra)) in boxes.iter().enumerate() {
        for (b, rb) in &boxes[i + 1..] {
            let apart = ra[0] + ra[2] <= rb[0] + 1e-6
                || rb[0] + rb[2] <= ra[0] + 1e-6
                || ra[1] + ra[3] <= rb[1] + 1e-6
                || rb[1] + rb[3] <= ra[1] + 1e-6;
            assert!(apart, "{a} {ra:?} overlaps {b} {rb:?}");
        }
    }
}

#[test]
fn v1_is_drawn_folded_with_every_node_of_every_tree_once_and_no_overlaps() {
    let dir = temp_dir("draw-folded");
    let svg = dir.join("v1.svg");
    run_ok(&[
        "draw",
        "trees/v1_full.yaml",
        "--out",
        svg.to_str().expect("path"),
    ]);
    let text = std::fs::read_to_string(&svg).expect("svg");
    let boxes = node_boxes(&text);
    let ids: BTreeSet<&str> = boxes.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(ids.len(), boxes.len(), "every node is drawn once");
    // The panels are the trees reachable from V1, each node of each definition drawn once.
    let titles: Vec<String> = elements(&text)
        .into_iter()
        .filter(|(n, a)| n == "text" && a.get("class").map(String::as_str) == Some("panel-title"))
        .map(|(_, a)| a["x"].clone())
        .collect();
    assert_eq!(titles.len(), 14, "V1 and the 13 trees it reaches");
    assert!(text.contains(">PackOne</text>"));
    assert!(
        text.contains("class=\"failure-edge\""),
        "red edges are drawn"
    );
    assert!(text.contains("<title>Pick (action)"), "ports on hover");
    assert_no_overlaps(&boxes);
}

#[test]
fn v1_is_drawn_expanded_as_the_whole_instance_tree() {
    let dir = temp_dir("draw-expanded");
    let svg = dir.join("v1.svg");
    run_ok(&[
        "draw",
        "trees/v1_full.yaml",
        "--subtrees",
        "expanded",
        "--out",
        svg.to_str().expect("path"),
    ]);
    let text = std::fs::read_to_string(&svg).expect("svg");
    let boxes = node_boxes(&text);
    let ids: BTreeSet<String> = boxes.iter().map(|(id, _)| id.clone()).collect();
    // 103: each of V1's three DropHeld instances (two in the toppling subtrees, one in
    // ReturnHeld) is a Fallback of DropAbove and ReleaseInPlace.
    let expected: BTreeSet<String> = (0..103).map(|i| format!("n{i}")).collect();
    assert_eq!(ids, expected, "the 103 nodes V1 builds, each once");
    assert_no_overlaps(&boxes);
    let png = dir.join("v1.png");
    run_ok(&[
        "draw",
        "trees/v1_full.yaml",
        "--out",
        png.to_str().expect("path"),
    ]);
    let bytes = std::fs::read(&png).expect("png");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn draw_refuses_other_formats_and_names_unknown_trees() {
    let out = tightpack()
        .args(["draw", "trees/v1_full.yaml", "--out", "v1.pdf"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: --out v1.pdf: the drawing is written as `.svg` or `.png`\n"
    );
    let dir = temp_dir("draw-unknown");
    let out = tightpack()
        .args(["draw", "trees/v1_full.yaml", "--tree", "PackTwo", "--out"])
        .arg(dir.join("x.svg"))
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: no tree `PackTwo` in the file set\n"
    );
}

#[test]
fn export_writes_btcpp_xml_of_the_file_set_with_a_model_of_our_nodes() {
    let xml = run_ok(&["export", "--xml", "trees/v1_full.yaml"]);
    let all = elements(&xml);
    assert_eq!(all[0].0, "root");
    assert_eq!(all[0].1["BTCPP_format"], "4");
    assert_eq!(all[0].1["main_tree_to_execute"], "V1");
    let trees: Vec<&str> = all
        .iter()
        .filter(|(n, _)| n == "BehaviorTree")
        .map(|(_, a)| a["ID"].as_str())
        .collect();
    assert_eq!(trees[0], "V1");
    assert!(trees.contains(&"PackOne") && trees.contains(&"PlaceFromAbove"));
    let pick = all
        .iter()
        .position(|(n, a)| n == "Action" && a.get("ID").map(String::as_str) == Some("Pick"))
        .expect("a model of Pick");
    assert_eq!(all[pick + 1].0, "input_port", "with its ports");
    assert!(
        !all.iter()
            .any(|(n, a)| n == "Control" && a.get("ID").map(String::as_str) == Some("Sequence")),
        "BehaviorTree.CPP's own nodes are not modelled"
    );
    let subtree = all
        .iter()
        .find(|(n, a)| n == "SubTree" && a.get("ID").map(String::as_str) == Some("PackingLoop"))
        .expect("V1's SubTree");
    assert_eq!(subtree.1["_autoremap"], "true");
}

#[test]
fn a_library_of_subtrees_is_drawn_and_exported_with_tree() {
    // trees/subtrees/place.yaml has no `main:`: `--tree` names the tree to build.
    let xml = run_ok(&[
        "export",
        "--xml",
        "trees/subtrees/place.yaml",
        "--tree",
        "PlaceWithPush",
    ]);
    let all = elements(&xml);
    assert_eq!(all[0].1["main_tree_to_execute"], "PlaceWithPush");
    let dir = temp_dir("library");
    let svg = dir.join("place.svg");
    run_ok(&[
        "draw",
        "trees/subtrees/place.yaml",
        "--tree",
        "PlaceWithPush",
        "--out",
        svg.to_str().expect("utf-8 path"),
    ]);
    let drawn = std::fs::read_to_string(&svg).expect("svg");
    assert!(!node_boxes(&drawn).is_empty());
    let out = tightpack()
        .args([
            "export",
            "--xml",
            "trees/subtrees/place.yaml",
            "--tree",
            "PlaceWithPsh",
        ])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "trees/subtrees/place.yaml:1:1: no tree `PlaceWithPsh` in `trees:`; did you mean \
         `PlaceWithPush`?\n"
    );
}

#[test]
fn export_needs_a_format() {
    let out = tightpack()
        .args(["export", "trees/v1_full.yaml"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: name the format: `tightpack export --xml TREE` (BehaviorTree.CPP 4 XML)\n"
    );
}

/// The changes of a JSON-lines trace: (µs, node path, to).
fn trace_changes(path: &std::path::Path) -> Vec<(u64, String, String)> {
    std::fs::read_to_string(path)
        .expect("trace")
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("json line");
            let t = v["t"].as_f64().expect("t");
            (
                (t * 1e6).round() as u64,
                v["node"].as_str().expect("node").to_string(),
                v["to"].as_str().expect("to").to_string(),
            )
        })
        .collect()
}

#[test]
fn a_btlog_of_a_simulated_v1_run_matches_its_trace() {
    let dir = temp_dir("btlog-v1");
    let (btlog, trace) = (dir.join("v1.btlog"), dir.join("v1.jsonl"));
    let out = tightpack()
        .args([
            "run",
            "trees/v1_full.yaml",
            "--max-ticks",
            "1600",
            "--btlog",
        ])
        .arg(&btlog)
        .arg("--trace")
        .arg(&trace)
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = Btlog::parse(&std::fs::read(&btlog).expect("btlog")).expect("a valid btlog");
    let changes = trace_changes(&trace);
    assert!(changes.len() > 100, "{} changes", changes.len());
    assert_eq!(log.transitions.len(), changes.len());
    // The UIDs are the node indices + 1, in the order `tightpack run --counters` lists nodes;
    // the XML names each node's type and the instance (`_fullpath`) of its SubTree.
    let main_nodes = log.nodes.values().filter(|n| n.instance.is_empty()).count();
    assert_eq!(main_nodes, 1, "V1's main tree is one SubTree node");
    assert_eq!(log.nodes[&1].type_name, "SubTree");
    assert_eq!(log.nodes[&2].instance, "PackingLoop::1");
    for (t, (time_us, path, to)) in log.transitions.iter().zip(&changes) {
        assert_eq!(t.time_us, *time_us, "{path}");
        assert_eq!(t.status.as_str(), to, "{path}");
        let node = &log.nodes[&t.uid];
        let label = path.rsplit('/').next().expect("label");
        let name = label.rsplit_once('[').map_or(label, |(n, _)| n);
        assert!(
            node.name == name || node.type_name == name,
            "{path} is uid {} {node:?}",
            t.uid
        );
    }
}

#[test]
fn run_flags_of_the_views_are_checked_before_the_run() {
    let cases: [(&[&str], &str); 3] = [
        (
            &["run", "trees/examples/retry.yaml", "--btlog", "x.log"],
            "error: --btlog x.log: the file name must end in `.btlog` (Groot2 opens only those)\n",
        ),
        (
            &[
                "run",
                "trees/examples/retry.yaml",
                "--monitor",
                "0.0.0.0:7450",
            ],
            "error: --monitor: refusing to serve the monitor on 0.0.0.0:7450, which is not a \
             loopback address: anyone who reaches it could watch and pause the run; add \
             --monitor-public to serve it there (with an access token)\n",
        ),
        (
            &["run", "trees/examples/retry.yaml", "--monitor", "somewhere"],
            "error: --monitor: `somewhere` is not an address: expected IP:PORT (127.0.0.1:7450, \
             [::1]:7450) or a port (put the tree file before --monitor, or write --monitor=ADDR)\n",
        ),
    ];
    for (args, message) in cases {
        let out = tightpack().args(args).output().expect("run");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr), message);
    }
}
