//! A self-contained HTML replay of one match: inline data and script drawing on a canvas, no network.

use std::fmt::Write as _;

use super::ReportError;
use super::svg::{ensure_finite, num, xml_escape};

/// The player script, kept in its own file so it reads as JavaScript.
const PLAYER_JS: &str = include_str!("replay.js");

/// How one fish is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct FishStyle {
    /// Short label drawn beside the fish (the paper's A, B, D).
    pub label: String,
    /// Fill colour, `#rgb` or `#rrggbb`.
    pub colour: String,
    /// Distance from the pose point forward to the nose, m.
    pub nose: f64,
    /// Body width, m.
    pub width: f64,
}

/// One fish in one frame, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayFish {
    /// Pose point, m.
    pub position: [f64; 2],
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f64,
    /// Tail joint points from the first joint to the tail tip, m.
    pub tail: Vec<[f64; 2]>,
}

/// Everything drawn at one control step.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayStep {
    /// Control step number.
    pub step: u32,
    /// Disk centre, m.
    pub disk: [f64; 2],
    /// One entry per fish of the scene, in the scene's order.
    pub fish: Vec<ReplayFish>,
}

/// Something worth telling in the play-by-play, at a step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReplayEvent {
    /// Control step at which it happened.
    pub step: u32,
    /// Human-readable description.
    pub text: String,
}

/// A recorded match ready to be drawn: the arena, the fish styles, the steps and the events.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayScene {
    /// Page title.
    pub title: String,
    /// Half width and half height of the tank, m (the tank spans `-hx..hx`, `-hy..hy`).
    pub tank_half_extents: [f64; 2],
    /// The goal pocket as `[x_min, y_min, x_max, y_max]`, m.
    pub gate: [f64; 4],
    /// Disk radius, m.
    pub disk_radius: f64,
    /// Time between steps, s (the control period).
    pub dt: f64,
    /// Drawing style of each fish.
    pub fish: Vec<FishStyle>,
    /// The recorded steps in step order (each drawn as one animation frame).
    pub steps: Vec<ReplayStep>,
    /// Play-by-play events in step order.
    pub events: Vec<ReplayEvent>,
    /// One-line result shown at the last frame, e.g. "goal at step 812".
    pub result: String,
    /// Start playing as soon as the page loads.
    pub autoplay: bool,
}

impl ReplayScene {
    /// Checks the scene is drawable: steps present, every number finite, positive sizes, one pose per fish,
    /// colours of the form `#rgb` / `#rrggbb`.
    pub fn validate(&self) -> Result<(), ReportError> {
        let bad = |msg: String| Err(ReportError::InvalidInput(msg));
        if self.steps.is_empty() {
            return bad("replay has no steps".into());
        }
        if self.fish.is_empty() {
            return bad("replay has no fish".into());
        }
        ensure_finite(
            "replay arena",
            &[
                self.tank_half_extents[0],
                self.tank_half_extents[1],
                self.disk_radius,
                self.dt,
            ],
        )?;
        ensure_finite("replay gate", &self.gate)?;
        if self.tank_half_extents.iter().any(|h| *h <= 0.0)
            || self.disk_radius <= 0.0
            || self.dt <= 0.0
        {
            return bad("replay tank, disk radius and dt must be positive".into());
        }
        if !(self.gate[0] < self.gate[2] && self.gate[1] < self.gate[3]) {
            return bad(format!("replay gate {:?} is not a rectangle", self.gate));
        }
        for style in &self.fish {
            if !is_hex_colour(&style.colour) {
                return bad(format!(
                    "fish colour `{}` is not #rgb or #rrggbb",
                    style.colour
                ));
            }
            ensure_finite("fish style", &[style.nose, style.width])?;
            if style.nose <= 0.0 || style.width <= 0.0 {
                return bad("fish nose offset and width must be positive".into());
            }
        }
        for frame in &self.steps {
            if frame.fish.len() != self.fish.len() {
                return bad(format!(
                    "frame at step {} has {} fish, the scene has {}",
                    frame.step,
                    frame.fish.len(),
                    self.fish.len()
                ));
            }
            ensure_finite("disk position", &frame.disk)?;
            for fish in &frame.fish {
                ensure_finite(
                    "fish pose",
                    &[fish.position[0], fish.position[1], fish.heading],
                )?;
                for point in &fish.tail {
                    ensure_finite("tail point", point)?;
                }
            }
        }
        Ok(())
    }

    /// The scene as the JavaScript object literal the player reads (`window.FISHPOLO_SCENE`).
    ///
    /// Frames are compact arrays `[step, disk_x, disk_y, [x, y, heading, tail_x0, tail_y0, ...], ...]`,
    /// positions rounded to 0.1 mm and angles to 1e-4 rad.
    pub fn to_js_literal(&self) -> Result<String, ReportError> {
        self.validate()?;
        let mut js = String::with_capacity(self.steps.len() * 40 * (1 + 4 * self.fish.len()));
        js.push('{');
        let _ = write!(
            js,
            "\"title\":{},\"tank\":[{},{}],\"gate\":[{}],\"disk_radius\":{},\"dt\":{},\"autoplay\":{},\"result\":{},",
            js_string(&self.title),
            num(self.tank_half_extents[0], 4),
            num(self.tank_half_extents[1], 4),
            self.gate
                .iter()
                .map(|v| num(*v, 4))
                .collect::<Vec<_>>()
                .join(","),
            num(self.disk_radius, 4),
            num(self.dt, 6),
            self.autoplay,
            js_string(&self.result)
        );
        js.push_str("\"fish\":[");
        for (i, style) in self.fish.iter().enumerate() {
            if i > 0 {
                js.push(',');
            }
            let _ = write!(
                js,
                "{{\"label\":{},\"colour\":{},\"nose\":{},\"width\":{}}}",
                js_string(&style.label),
                js_string(&style.colour),
                num(style.nose, 4),
                num(style.width, 4)
            );
        }
        js.push_str("],\"events\":[");
        for (i, event) in self.events.iter().enumerate() {
            if i > 0 {
                js.push(',');
            }
            let _ = write!(js, "[{},{}]", event.step, js_string(&event.text));
        }
        js.push_str("],\"frames\":[\n");
        for (i, frame) in self.steps.iter().enumerate() {
            if i > 0 {
                js.push_str(",\n");
            }
            let _ = write!(
                js,
                "[{},{},{}",
                frame.step,
                num(frame.disk[0], 4),
                num(frame.disk[1], 4)
            );
            for fish in &frame.fish {
                let _ = write!(
                    js,
                    ",[{},{},{}",
                    num(fish.position[0], 4),
                    num(fish.position[1], 4),
                    num(fish.heading, 4)
                );
                for p in &fish.tail {
                    let _ = write!(js, ",{},{}", num(p[0], 4), num(p[1], 4));
                }
                js.push(']');
            }
            js.push(']');
        }
        js.push_str("\n]}");
        Ok(js)
    }
}

/// The replay as one self-contained HTML page: a canvas, play/pause, a step slider, a speed choice and the
/// recent events; the steps and the player script are inline, nothing is fetched.
///
/// After each drawn frame the page sets `<body data-frames-drawn="N">`, which tests read back.
pub fn replay_html(scene: &ReplayScene) -> Result<String, ReportError> {
    let data = scene.to_js_literal()?;
    let title = xml_escape(&scene.title);
    let legend: String = scene
        .fish
        .iter()
        .map(|f| {
            format!(
                "<span class=\"chip\" style=\"background:{}\"></span>{} ",
                f.colour,
                xml_escape(&f.label)
            )
        })
        .collect();
    let mut html = String::with_capacity(data.len() + PLAYER_JS.len() + 4096);
    let _ = write!(
        html,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 16px; color: #20303c; background: #fff; }}
#controls {{ display: flex; gap: 12px; align-items: center; margin: 8px 0; }}
#step {{ flex: 1; }}
#events {{ white-space: pre; font-family: monospace; font-size: 13px; min-height: 8em; }}
.chip {{ display: inline-block; width: 12px; height: 12px; border-radius: 6px; margin: 0 4px 0 10px; vertical-align: middle; }}
canvas {{ border: 1px solid #ccd; max-width: 100%; }}
</style>
</head>
<body data-frames-drawn="0">
<script>
window.addEventListener("error", function (e) {{ document.body.dataset.error = String(e.message); }});
</script>
<h1 style="font-size:18px">{title}</h1>
<div>{legend}<span class="chip" style="background:#f39c12"></span>disk</div>
<canvas id="tank" width="960" height="660"></canvas>
<div id="controls">
<button id="play" type="button">Play</button>
<input id="step" type="range" min="0" max="0" value="0" aria-label="step">
<label>speed <select id="speed"><option value="1">1x</option><option value="4" selected>4x</option><option value="16">16x</option></select></label>
</div>
<div id="label"></div>
<div style="font-size:12px;color:#667">space: play / pause; arrow keys: step (shift: 10 steps)</div>
<div id="events"></div>
<script>
window.FISHPOLO_SCENE = {data};
</script>
<script>
{PLAYER_JS}</script>
</body>
</html>
"#
    );
    Ok(html)
}

/// A JSON string literal that is also safe inside an HTML `<script>` element.
fn js_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            // `<` and `>` escaped so the data can never close the script element or open a comment.
            '<' => out.push_str("\\u003c"),
            '>' => out.push_str("\\u003e"),
            '&' => out.push_str("\\u0026"),
            '\u{2028}' => out.push_str("\\u2028"),
            '\u{2029}' => out.push_str("\\u2029"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn is_hex_colour(text: &str) -> bool {
    let digits = text.strip_prefix('#').unwrap_or("");
    (digits.len() == 3 || digits.len() == 6) && digits.chars().all(|c| c.is_ascii_hexdigit())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo_scene::demo_scene;

    #[test]
    fn html_is_self_contained_and_embeds_frames() {
        let scene = demo_scene(25);
        let html = replay_html(&scene).unwrap();
        let lower = html.to_lowercase();
        assert!(
            !lower.contains("http://") && !lower.contains("https://"),
            "no URLs"
        );
        assert!(!lower.contains("<script src"), "no external scripts");
        assert!(!lower.contains("<link"), "no external style sheets");
        assert!(!lower.contains("@import") && !lower.contains("url("));
        // One frame literal per line, 25 of them.
        let frames_start = html.find("\"frames\":[\n").unwrap();
        let frames_end = html[frames_start..].find("\n]}").unwrap() + frames_start;
        let frame_lines = html[frames_start..frames_end].lines().skip(1).count();
        assert_eq!(frame_lines, 25);
        assert!(html.contains("data-frames-drawn=\"0\""));
        assert!(html.contains(PLAYER_JS));
        // The event text with markup is escaped, never raw.
        assert!(html.contains("end \\u003cof\\u003e demo"));
        assert!(!html.contains("end <of> demo"));
    }

    #[test]
    fn frame_literal_layout() {
        let scene = demo_scene(2);
        let js = scene.to_js_literal().unwrap();
        let second = js.lines().find(|l| l.starts_with("[1,")).unwrap();
        // step, disk x, disk y, then 3 fish arrays of 3 + 2 * 4 numbers each.
        let fish_arrays = second.matches(",[").count();
        assert_eq!(fish_arrays, 3);
        let numbers = second
            .split([',', '[', ']'])
            .filter(|s| !s.is_empty())
            .count();
        assert_eq!(numbers, 3 + 3 * (3 + 8));
    }

    #[test]
    fn invalid_scenes_are_rejected() {
        let mut scene = demo_scene(3);
        scene.steps[1].fish[0].heading = f64::NAN;
        assert!(replay_html(&scene).is_err());

        let mut scene = demo_scene(3);
        scene.steps[2].fish.pop();
        assert!(replay_html(&scene).is_err());

        let mut scene = demo_scene(3);
        scene.fish[0].colour = "red\"><script>".into();
        assert!(replay_html(&scene).is_err());

        let mut scene = demo_scene(0);
        assert!(replay_html(&scene).is_err());
        scene = demo_scene(2);
        scene.gate = [1.0, 0.5, 0.9, 0.6];
        assert!(replay_html(&scene).is_err());
    }

    #[test]
    fn js_strings_cannot_break_out() {
        assert_eq!(js_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
        assert_eq!(js_string("</script>"), "\"\\u003c/script\\u003e\"");
        assert_eq!(js_string("\u{1}"), "\"\\u0001\"");
    }
}
