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

/// Draws the pictures of `vtk_dir` (what `--vtk` or the demo wrote) into `out`
/// (`render_solid.png`, `render_shell.png`, for the models whose files are there).
pub fn render(vtk_dir: &Path, out: &Path) -> Result<RenderReport, RenderError> {
    let pvbatch = on_path("pvbatch").ok_or(RenderError::NotInstalled("pvbatch"))?;
    let has_display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    let mut cmd = if has_display {
        Command::new(&pvbatch)
    } else {
        let xvfb = on_path("xvfb-run").ok_or(RenderError::NotInstalled("xvfb-run"))?;
        let mut c = Command::new(xvfb);
        // A 24-bit screen: Xvfb's default depth has no GLX visual for ParaView.
        c.args(["-a", "-s", "-screen 0 1920x1080x24"]).arg(&pvbatch);
        c
    };
    std::fs::create_dir_all(out)
        .map_err(|e| RenderError::Failed(format!("{}: {e}", out.display())))?;
    let script = out.join(format!(".snapcap_render_{}.py", std::process::id()));
    std::fs::write(&script, SCRIPT)
        .map_err(|e| RenderError::Failed(format!("{}: {e}", script.display())))?;
    // The script's output goes to files: a pipe left unread would fill and stall it.
    let log = |ext: &str| out.join(format!(".snapcap_render_{}.{ext}", std::process::id()));
    let (out_log, err_log) = (log("out"), log("err"));
    let files =
        std::fs::File::create(&out_log).and_then(|o| Ok((o, std::fs::File::create(&err_log)?)));
    let result = match files {
        Ok((o, e)) => match cmd
            .arg(&script)
            .arg(vtk_dir)
            .arg(out)
            .stdin(Stdio::null())
            .stdout(o)
            .stderr(e)
            .spawn()
        {
            Ok(c) => wait(c, &out_log, &err_log),
            Err(e) => Err(RenderError::Failed(format!("pvbatch did not start: {e}"))),
        },
        Err(e) => Err(RenderError::Failed(format!("{}: {e}", out.display()))),
    };
    for f in [&script, &out_log, &err_log] {
        let _ = std::fs::remove_file(f);
    }
    result
}

fn wait(
    mut child: std::process::Child,
    out_log: &Path,
    err_log: &Path,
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
            let stderr = std::fs::read_to_string(err_log).unwrap_or_default();
            let tail: Vec<&str> = stderr.lines().rev().take(8).collect();
            Err(RenderError::Failed(format!(
                "pvbatch ended with {} ({}): {}",
                status,
                r.map_or("no report".to_string(), |r| {
                    serde_json::to_string(&r).unwrap_or_default()
                }),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            )))
        }
    }
}
