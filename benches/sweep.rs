//! GOAL: the speed of a large shell sweep as a user runs it: `snapcap sweep` on the 1008
//! caps of examples/sweeps/thousand_caps.toml (edge and bulk over theta_a/theta, three
//! depths, three Poisson ratios), as a whole process on all cores, with and without the
//! symmetry check (`modes = 0`).
//!
//!     cargo bench --bench sweep

use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};

fn sweep(c: &mut Criterion) {
    let bin = env!("CARGO_BIN_EXE_snapcap");
    let dir = std::env::temp_dir().join(format!("snapcap-bench-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/sweeps/thousand_caps.toml"
    );
    let text = std::fs::read_to_string(file).unwrap();
    let no_modes = dir.join("no_modes.toml");
    std::fs::write(
        &no_modes,
        text.replace("models = [\"shell\"]", "models = [\"shell\"]\nmodes = 0"),
    )
    .unwrap();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    for (name, sweep) in [
        (
            "1008 shell caps, symmetry check",
            std::path::PathBuf::from(file),
        ),
        ("1008 shell caps, no symmetry check", no_modes),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let out = dir.join("out.jsonl");
                let _ = std::fs::remove_file(&out);
                let st = Command::new(bin)
                    .args([
                        "sweep",
                        sweep.to_str().unwrap(),
                        "--out",
                        out.to_str().unwrap(),
                    ])
                    .output()
                    .unwrap();
                assert!(
                    st.status.success(),
                    "{}",
                    String::from_utf8_lossy(&st.stderr)
                );
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
