//! Opens a replay page in headless Chromium and checks it loads without console errors and draws frames.
//!
//! Needs Debian's `chromium`: `bash scripts/test.sh` (the README's test command) installs it when run as
//! root. Without a browser the tests are skipped with one message, unless `FISHPOLO_REQUIRE_BROWSER=1`
//! (set by the script). `FISHPOLO_SKIP_BROWSER=1` skips them; `FISHPOLO_CHROMIUM=/path/to/chromium` uses
//! another binary.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use polo_lab::evaluation::HELD_OUT_SEED_BASE;
use polo_report::{
    FishStyle, ReplayEvent, ReplayFish, ReplayScene, ReplayStep, replay_html, scene_from_recording,
    write_atomic,
};
use strategies::blocker::{BlockerKind, make_brain};
use strategies::game::{GameConfig, run_trial};

#[path = "support/demo_scene.rs"]
mod demo_scene;
use demo_scene::demo_scene;

/// Upper bound for one browser run; a healthy run takes one or two seconds.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(90);
/// Virtual time the page may run before its DOM is dumped, ms: enough for many timer ticks.
const VIRTUAL_TIME_BUDGET_MS: u32 = 3000;

/// How to get a browser, printed once when none is found.
const NO_BROWSER: &str = "headless Chromium not found: run `bash scripts/test.sh` as root (it installs Debian's \
                          chromium), or install it yourself (apt-get install --no-install-recommends chromium \
                          fonts-dejavu-core), or set FISHPOLO_CHROMIUM=/path/to/chromium";

/// The browser to use: `FISHPOLO_CHROMIUM`, else `chromium` on `PATH`, else `/usr/bin/chromium`.
///
/// `None` skips the test: with `FISHPOLO_SKIP_BROWSER=1`, or when no browser is found (one message for all
/// the tests of this file). With `FISHPOLO_REQUIRE_BROWSER=1` (set by `scripts/test.sh`, which provisions
/// the browser first) a missing browser fails the test instead.
fn chromium() -> Option<PathBuf> {
    if std::env::var_os("FISHPOLO_SKIP_BROWSER").is_some_and(|v| v == "1") {
        return None;
    }
    let found = match std::env::var_os("FISHPOLO_CHROMIUM") {
        Some(path) => Some(PathBuf::from(path)).filter(|p| p.exists()),
        None => on_path("chromium")
            .or_else(|| Some(PathBuf::from("/usr/bin/chromium")).filter(|p| p.exists())),
    };
    if found.is_none() {
        assert!(
            std::env::var_os("FISHPOLO_REQUIRE_BROWSER").is_none_or(|v| v != "1"),
            "{NO_BROWSER}"
        );
        static SAID: std::sync::Once = std::sync::Once::new();
        // Straight to stderr: the test harness captures `eprintln!`, and a skip must be seen.
        SAID.call_once(|| {
            let _ = writeln!(std::io::stderr(), "browser tests skipped: {NO_BROWSER}");
        });
    }
    found
}

/// The first executable file called `name` in a directory of `PATH`.
fn on_path(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fishpolo-chromium-{tag}-{}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What the browser reported after running the page.
struct PageRun {
    /// The DOM after the page's scripts ran.
    dom: String,
    /// Chromium's log (console messages appear as `...:CONSOLE:<line>] "message"`).
    log: String,
}

fn run_page(browser: &Path, page: &Path, profile: &Path) -> PageRun {
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--virtual-time-budget={VIRTUAL_TIME_BUDGET_MS}"))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    // Drain both pipes on threads so a chatty browser never blocks on a full pipe.
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).map(|_| s)
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stderr, &mut s).map(|_| s)
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > BROWSER_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within {BROWSER_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let dom = out.join().unwrap().unwrap();
    let log = err.join().unwrap().unwrap();
    assert!(status.success(), "chromium failed ({status}):\n{log}");
    PageRun { dom, log }
}

fn body_attribute(dom: &str, name: &str) -> Option<String> {
    let start = dom.find("<body")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let key = format!("{name}=\"");
    let at = tag.find(&key)? + key.len();
    Some(tag[at..at + tag[at..].find('"')?].to_string())
}

fn console_lines(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

fn check_scene_in_browser(tag: &str, scene: &ReplayScene) {
    let Some(browser) = chromium() else {
        return;
    };
    let dir = scratch_dir(tag);
    let page = dir.join("replay.html");
    write_atomic(&page, replay_html(scene).unwrap().as_bytes()).unwrap();
    let run = run_page(&browser, &page, &dir.join("profile"));

    let console = console_lines(&run.log);
    assert!(
        console.is_empty(),
        "the page wrote to the console:\n{}",
        console.join("\n")
    );
    assert_eq!(body_attribute(&run.dom, "data-error"), None, "script error");
    let drawn: usize = body_attribute(&run.dom, "data-frames-drawn")
        .expect("the player marks drawn frames on <body>")
        .parse()
        .unwrap();
    assert!(
        drawn >= 2,
        "autoplay should draw several frames, drew {drawn}"
    );
    let frame: usize = body_attribute(&run.dom, "data-frame")
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        frame > 0 && frame < scene.steps.len(),
        "playback advanced to frame {frame}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn demo_replay_plays_in_headless_chromium() {
    check_scene_in_browser("demo", &demo_scene(400));
}

#[test]
fn recorded_match_replay_plays_in_headless_chromium() {
    let game = GameConfig {
        max_steps: 600,
        ..GameConfig::default()
    };
    let mut brain = make_brain(BlockerKind::HandCoded, None).unwrap();
    let report = run_trial(&game, brain.as_mut(), HELD_OUT_SEED_BASE, true).unwrap();
    let scene =
        scene_from_recording(report.recording.as_ref().unwrap(), "match", "result").unwrap();
    check_scene_in_browser("match", &scene);
}

#[test]
fn console_errors_are_detected() {
    // The checker itself must notice a broken page, or the test above proves nothing.
    let Some(browser) = chromium() else {
        return;
    };
    let dir = scratch_dir("broken");
    let page = dir.join("broken.html");
    let html = replay_html(&demo_scene(5))
        .unwrap()
        .replace("draw(0);", "draw(0); notAFunction();");
    write_atomic(&page, html.as_bytes()).unwrap();
    let run = run_page(&browser, &page, &dir.join("profile"));
    assert!(
        !console_lines(&run.log).is_empty(),
        "uncaught error reaches the log"
    );
    assert!(body_attribute(&run.dom, "data-error").is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}
