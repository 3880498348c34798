//! Pictures of a VTK directory drawn by ParaView: the revolved cap at its stress-free state
//! and at the first fold, coloured by von Mises stress (solid) or the bending moment M_s
//! (shell). The drawing is `scripts/render.py`, embedded here and run by `pvbatch` (under
//! `xvfb-run` when there is no display); it also reads every .pvd series back with
//! ParaView and checks that its times increase.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use thiserror::Error;

/// The pvbatch script (scripts/render.py).
pub const SCRIPT: &str = include_str!("../../scripts/render.py");

/// How to get ParaView when it is missing.
pub const INSTALL_HINT: &str = "install Debian's paraview, python3-paraview and xvfb \
     (apt-get install paraview python3-paraview xvfb), then run `snapcap render DIR`";

/// The longest a drawing may take before it is stopped.
const TIMEOUT: Duration = Duration::from_secs(300);

#[derive(Debug, Error)]
pub enum RenderError {
    /// pvbatch (or, without a display, xvfb-run) is not on the PATH.
    #[error("{0} was not found: {INSTALL_HINT}")]
    NotInstalled(&'static str),
    #[error("{0}")]
    Failed(String),
}

/// What the script reports: the pictures and the series it read back.
#[derive(Debug, serde::Deserialize, serde::Serialize)]
pub struct RenderReport {
    pub pictures: Vec<serde_json::Value>,
    pub series: serde_json::Map<String, serde_json::Value>,
}

fn on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

/// How many times a drawing is tried when its X server could not be reached (an Xvfb
/// that lost the race for its display number, or died starting).
const ATTEMPTS: usize = 3;

/// Draws the pictures of `vtk_dir` (what `--vtk` or the demo wrote) into `out`
/// (`render_solid.png`, `render_shell.png`, for the models whose files are there).
///
/// pvbatch runs under `xvfb-run` whenever that is installed, display or not: the pictures
/// are drawn off screen, and a `DISPLAY` that names no reachable server (as on some CI
/// runners) would otherwise abort ParaView. Without xvfb-run, a set `DISPLAY` is used.
pub fn render(vtk_dir: &Path, out: &Path) -> Result<RenderReport, RenderError> {
    let pvbatch = on_path("pvbatch").ok_or(RenderError::NotInstalled("pvbatch"))?;
    let xvfb = on_path("xvfb-run");
    let has_display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    if xvfb.is_none() && !has_display {
        return Err(RenderError::NotInstalled("xvfb-run"));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| RenderError::Failed(format!("{}: {e}", out.display())))?;
    let file = |ext: &str| out.join(format!(".snapcap_render_{}.{ext}", std::process::id()));
    let script = file("py");
    std::fs::write(&script, SCRIPT)
        .map_err(|e| RenderError::Failed(format!("{}: {e}", script.display())))?;
    // The script's output goes to files: a pipe left unread would fill and stall it.
    let (out_log, err_log, x_log) = (file("out"), file("err"), file("xvfb"));
    let mut result = Err(RenderError::Failed("pvbatch was not run".into()));
    for _ in 0..ATTEMPTS {
        let mut cmd = match &xvfb {
            Some(xvfb) => {
                let mut c = Command::new(xvfb);
                // A 24-bit screen: Xvfb's default depth has no GLX visual for ParaView.
                c.args(["-a", "-s", "-screen 0 1920x1080x24", "-e"])
                    .arg(&x_log)
                    .arg(&pvbatch);
                c
            }
            None => Command::new(&pvbatch),
        };
        cmd.arg(&script).arg(vtk_dir).arg(out).stdin(Stdio::null());
        result = run_once(cmd, &out_log, &err_log, &x_log);
        match &result {
            Err(RenderError::Failed(why)) if why.contains(NO_SERVER) => continue,
            _ => break,
        }
    }
    for f in [&script, &out_log, &err_log, &x_log] {
        let _ = std::fs::remove_file(f);
    }
    result
}

/// What VTK says when its window finds no X server (it then aborts).
const NO_SERVER: &str = "bad X server connection";

fn run_once(
    mut cmd: Command,
    out_log: &Path,
    err_log: &Path,
    x_log: &Path,
) -> Result<RenderReport, RenderError> {
    let files =
        std::fs::File::create(out_log).and_then(|o| Ok((o, std::fs::File::create(err_log)?)));
    match files {
        Ok((o, e)) => match cmd.stdout(o).stderr(e).spawn() {
            Ok(c) => wait(c, out_log, err_log, x_log),
            Err(e) => Err(RenderError::Failed(format!("pvbatch did not start: {e}"))),
        },
        Err(e) => Err(RenderError::Failed(format!("{}: {e}", out_log.display()))),
    }
}

/// `text` without its terminal colour codes (ParaView's log colours its lines).
fn plain(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            s.push(c);
        }
    }
    s
}

fn wait(
    mut child: std::process::Child,
    out_log: &Path,
    err_log: &Path,
    x_log: &Path,
) -> Result<RenderReport, RenderError> {
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                return Err(RenderError::Failed(format!(
                    "pvbatch did not finish within {} s",
                    TIMEOUT.as_secs()
                )));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(RenderError::Failed(format!("pvbatch: {e}"))),
        }
    };
    let stdout = std::fs::read_to_string(out_log).unwrap_or_default();
    let report = stdout
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str::<RenderReport>(l).ok());
    match (status.success(), report) {
        (true, Some(r)) => Ok(r),
        (_, r) => {
            let stderr = plain(&std::fs::read_to_string(err_log).unwrap_or_default());
            // VTK's errors first (they say why), then the last lines (where it stopped).
            let errors = stderr.lines().filter(|l| l.contains("ERR|")).take(4);
            let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
            let why: Vec<&str> = errors.chain(tail.into_iter().rev()).collect();
            let xvfb = std::fs::read_to_string(x_log).unwrap_or_default();
            let xvfb: Vec<&str> = xvfb.lines().filter(|l| !l.trim().is_empty()).collect();
            Err(RenderError::Failed(format!(
                "pvbatch ended with {} ({}): {}{}",
                status,
                r.map_or("no report".to_string(), |r| {
                    serde_json::to_string(&r).unwrap_or_default()
                }),
                why.join(" | "),
                if xvfb.is_empty() {
                    String::new()
                } else {
                    format!("; Xvfb said: {}", xvfb.join(" | "))
                }
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn plain_drops_terminal_colours() {
        let coloured = "\u{1b}[0m\u{1b}[31m(   3.0s) [pvbatch ] ERR| bad X server\u{1b}[0m";
        assert_eq!(
            super::plain(coloured),
            "(   3.0s) [pvbatch ] ERR| bad X server"
        );
    }
}
