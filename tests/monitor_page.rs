//! The monitor page in a real browser: headless Chromium (Debian's `chromium`, which
//! `.ci/run` installs) driven over the DevTools protocol loads the page of a short simulated
//! V1 run and checks that node statuses change, the counters rise and the camera frame is
//! not blank; it saves a screenshot as `target/tmp/monitor-page.png`.

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use base64::Engine;
use tungstenite::{Message, WebSocket};

/// Kills a child process when dropped (a failing test leaves nothing running).
struct Reaped(Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts a child and hands back the first stderr line containing `marker` (the rest of its
/// stderr is drained so the child never blocks on a full pipe).
fn spawn_and_find(
    mut command: Command,
    marker: &'static str,
    timeout: Duration,
) -> (Reaped, String) {
    let mut child = command
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {command:?}: {e} (the browser test needs Debian's chromium: apt-get install chromium)"));
    let stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut sent = false;
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if !sent && line.contains(marker) {
                let _ = tx.send(line);
                sent = true;
            }
        }
    });
    let line = rx.recv_timeout(timeout).unwrap_or_else(|_| {
        panic!("no `{marker}` on the stderr of {command:?} within {timeout:?}")
    });
    (Reaped(child), line)
}

/// A DevTools-protocol session with one page of the browser.
struct DevTools {
    socket: WebSocket<TcpStream>,
    session: String,
    next_id: u64,
}

impl DevTools {
    fn connect(ws_url: &str, page_url: &str) -> DevTools {
        let rest = ws_url.strip_prefix("ws://").expect("a ws:// URL");
        let host = rest.split('/').next().expect("host:port");
        let stream = TcpStream::connect(host).expect("connect to the browser");
        stream
            .set_read_timeout(Some(Duration::from_secs(60)))
            .expect("timeout");
        let (socket, _) = tungstenite::client(ws_url, stream).expect("websocket handshake");
        let mut tools = DevTools {
            socket,
            session: String::new(),
            next_id: 0,
        };
        let target = tools.call("Target.createTarget", serde_json::json!({"url": page_url}));
        let target = target["targetId"].as_str().expect("targetId").to_string();
        let attached = tools.call(
            "Target.attachToTarget",
            serde_json::json!({"targetId": target, "flatten": true}),
        );
        tools.session = attached["sessionId"]
            .as_str()
            .expect("sessionId")
            .to_string();
        tools
    }

    /// Sends a command (to the page once attached) and waits for its result.
    fn call(&mut self, method: &str, params: serde_json::Value) -> serde_json::Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = serde_json::json!({"id": id, "method": method, "params": params});
        if !self.session.is_empty() {
            message["sessionId"] = self.session.clone().into();
        }
        self.socket
            .send(Message::text(message.to_string()))
            .expect("send");
        loop {
            let reply = self.socket.read().expect("read from the browser");
            let Message::Text(text) = reply else { continue };
            let value: serde_json::Value = serde_json::from_str(text.as_str()).expect("json");
            if value["id"].as_u64() == Some(id) {
                assert!(value.get("error").is_none(), "{method}: {value}");
                return value["result"].clone();
            }
        }
    }

    /// Evaluates an expression in the page and returns its value.
    fn eval(&mut self, expression: &str) -> serde_json::Value {
        let result = self.call(
            "Runtime.evaluate",
            serde_json::json!({"expression": expression, "returnByValue": true, "awaitPromise": true}),
        );
        assert!(
            result.get("exceptionDetails").is_none(),
            "{expression}: {result}"
        );
        result["result"]["value"].clone()
    }

    /// Evaluates `expression` every 250 ms until `done` accepts its value.
    fn wait_for(
        &mut self,
        expression: &str,
        timeout: Duration,
        done: impl Fn(&serde_json::Value) -> bool,
    ) -> serde_json::Value {
        let start = Instant::now();
        loop {
            let value = self.eval(expression);
            if done(&value) {
                return value;
            }
            assert!(
                start.elapsed() < timeout,
                "`{expression}` still {value} after {timeout:?}"
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }
}

const PICKS: &str = "Number(document.querySelector('[data-counter=picks]')?.textContent ?? -1)";
const STATUSES: &str = "JSON.stringify([...window.monitor.statuses].filter(([, [s]]) => s !== 'idle').map(([id, [s]]) => id + ':' + s).sort())";
/// Standard deviation of the brightness of the first colour frame (-1 until it loaded).
const FRAME_SPREAD: &str = "(() => { const img = document.querySelector('#frames img.colour');
  if (!img || !img.complete || img.naturalWidth === 0) return -1;
  const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;
  const g = c.getContext('2d'); g.drawImage(img, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data; let n = 0, s = 0, s2 = 0;
  for (let i = 0; i < d.length; i += 4 * 31) { const v = (d[i] + d[i + 1] + d[i + 2]) / 3; n++; s += v; s2 += v * v; }
  const m = s / n; return Math.sqrt(s2 / n - m * m); })()";

#[test]
fn the_page_shows_a_simulated_run_live() {
    let mut run = Command::new(env!("CARGO_BIN_EXE_tightpack"));
    run.current_dir(env!("CARGO_MANIFEST_DIR")).args([
        "run",
        "trees/v1_full.yaml",
        "--max-ticks",
        "6000",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-wait",
    ]);
    let (_run, line) = spawn_and_find(run, "monitor: http://", Duration::from_secs(120));
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .expect("the monitor's URL")
        .to_string();

    let profile = std::env::temp_dir().join(format!("tightpack-chromium-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    let chromium = std::env::var("TIGHTPACK_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let mut browser = Command::new(chromium);
    browser.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--remote-debugging-port=0",
        "--window-size=1600,1000",
    ]);
    browser
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("about:blank");
    let (_browser, line) =
        spawn_and_find(browser, "DevTools listening on", Duration::from_secs(60));
    let ws = line
        .split_whitespace()
        .last()
        .expect("the DevTools URL")
        .to_string();
    let mut page = DevTools::connect(&ws, &url);

    let minute = Duration::from_secs(60);
    let tree_nodes = page.wait_for(
        "document.querySelectorAll('#tree-canvas .node').length",
        minute,
        |v| v.as_u64().unwrap_or(0) > 20,
    );
    // At most the 103 nodes V1 builds.
    assert!(tree_nodes.as_u64().unwrap_or(0) <= 103);
    // The counters rise while the run goes on, and the node statuses change with them.
    let first = page.wait_for(PICKS, Duration::from_secs(240), |v| {
        v.as_i64().unwrap_or(-1) >= 0
    });
    let first_statuses = page.eval(STATUSES);
    let first = first.as_i64().unwrap_or(0);
    let risen = page.wait_for(PICKS, Duration::from_secs(300), |v| {
        v.as_i64().unwrap_or(-1) > first
    });
    let later_statuses = page.wait_for(STATUSES, minute, |v| *v != first_statuses);
    assert_ne!(first_statuses, later_statuses);
    assert!(
        page.eval("window.monitor.applied").as_u64().unwrap_or(0) > 10,
        "status changes reached the page"
    );
    // A camera frame arrived and shows something (not one flat colour).
    let spread = page.wait_for(FRAME_SPREAD, minute, |v| v.as_f64().unwrap_or(-1.0) >= 0.0);
    assert!(
        spread.as_f64().unwrap_or(0.0) > 10.0,
        "the frame is blank (brightness spread {spread})"
    );
    // The bins from above are drawn (the simulator knows the true poses).
    let objects = page.wait_for(
        "document.querySelectorAll('#topdown polygon.object').length",
        minute,
        |v| v.as_u64().unwrap_or(0) > 0,
    );
    assert_eq!(objects.as_u64(), Some(9), "the nine soap bars");

    let shot = page.call(
        "Page.captureScreenshot",
        serde_json::json!({"format": "png"}),
    );
    let png = base64::engine::general_purpose::STANDARD
        .decode(shot["data"].as_str().expect("data"))
        .expect("base64");
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-page.png");
    std::fs::write(&out, &png).expect("write the screenshot");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    eprintln!("picks {first} → {risen}; screenshot {}", out.display());
    let _ = std::fs::remove_dir_all(&profile);
}
