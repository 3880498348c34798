use snapcap::run::solid_kappa_c as kappa_c;
use solid2d::cap::{ActiveRegion, SolidCapParams, Stimulus};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let case = a.get(1).map(|s| s.as_str()).unwrap_or("edge");
    let base = match case {
        "bilayer" => SolidCapParams {
            stimulus: Stimulus::bilayer(0.5, 0.23, 0.96, 0.5),
            ..SolidCapParams::reference_cap()
        },
        _ => SolidCapParams {
            config: ActiveRegion::Edge,
            theta_a: 0.4,
            ..SolidCapParams::reference_cap()
        },
    };
    for pair in a[2..].iter() {
        let v: Vec<usize> = pair.split('x').map(|s| s.parse().unwrap()).collect();
        let g: f64 = std::env::var("G")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(4.0);
        let p = SolidCapParams {
            n_thick: v[0],
            n_merid: v[1],
            grading: g,
            ..base.clone()
        };
        let t = std::time::Instant::now();
        let k = kappa_c(p).unwrap().unwrap();
        println!(
            "{case} {}x{}: {:.12e} ({:.2}s)",
            v[0],
            v[1],
            k,
            t.elapsed().as_secs_f64()
        );
    }
}
