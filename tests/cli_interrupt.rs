//! Ctrl-C (SIGINT) halts the whole tree: every running node gets its halt, the run reports
//! failure with exit status 3, and the result file, the trace and the summary are still
//! written. SIGTERM (what `kill`, systemd and CI runners send) and SIGHUP do the same.

use std::process::{Command, Stdio};

#[cfg(unix)]
#[test]
fn sigint_halts_every_running_node() {
    signal_halts_every_running_node("INT");
}

#[cfg(unix)]
#[test]
fn sigterm_halts_every_running_node() {
    signal_halts_every_running_node("TERM");
}

#[cfg(unix)]
fn signal_halts_every_running_node(signal: &str) {
    let dir = std::env::temp_dir().join(format!(
        "tightpack-cli-interrupt-{signal}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let tree = dir.join("forever.yaml");
    // Two branches that never finish (about three years of world time each).
    std::fs::write(
        &tree,
        r#"main: Main
trees:
  Main:
    Parallel:
      children:
        - Sleep: { msec: 100000000000, _onHalted: "left := 'halted'" }
        - Sleep: { msec: 100000000000, _onHalted: "right := 'halted'" }
"#,
    )
    .unwrap();
    let result = dir.join("r.json");
    let trace = dir.join("trace.jsonl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tightpack"))
        .args(["-vvv", "run"])
        .arg(&tree)
        .arg("--result-json")
        .arg(&result)
        .arg("--trace")
        .arg(&trace)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until both sleeps run (the handler is in place before the first tick, and a node
    // that never started has nothing to halt: a signal before the first tick would find no
    // running node), then interrupt it as a terminal would.
    let stderr = child.stderr.take().unwrap();
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(stderr));
    let (mut handler, mut running) = (false, false);
    while !(handler && running) {
        match lines.next() {
            Some(Ok(line)) => {
                handler |= line.contains("Ctrl-C halts the tree");
                running |=
                    line.contains(r#"node="Main/Parallel[0]/Sleep[1]" from="idle" to="running""#);
            }
            other => panic!("the run ended before both sleeps ran: {other:?}"),
        }
    }
    let status = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(status.success());
    // Keep draining stderr so the child never blocks on a full pipe.
    let drain = std::thread::spawn(move || lines.count());
    let out = child.wait_with_output().unwrap();
    let _ = drain.join();
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("interrupted; tree halted"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&result).unwrap()).unwrap();
    assert_eq!(json["status"], "failure");
    assert_eq!(json["blackboard"]["left"], "halted");
    assert_eq!(json["blackboard"]["right"], "halted");
    assert!(json["ticks"].as_u64().unwrap() > 0);
    let trace = std::fs::read_to_string(&trace).unwrap();
    assert!(trace.lines().count() > 2, "{trace}");
    let _ = std::fs::remove_dir_all(&dir);
}
