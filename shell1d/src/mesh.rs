//! Graded meridian meshes with the active/passive interface on a node.
//!
//! Node density rho(S) = 1 + g [exp(-(L - S)/l) + exp(-|S - S_i|/l)] with the boundary
//! layer width l = sqrt(R h) (the bending boundary layer of a spherical shell), g the
//! grading strength and S_i the interface. Elements are shared between the segments
//! [0, S_i] and [S_i, L] in proportion to the integral of rho over each, and nodes
//! equidistribute that integral within each segment.

/// Node arc lengths S_0 = 0 < ... < S_N = L (mm), with `interface` (if any) a node.
pub fn graded_nodes(
    length: f64,
    layer: f64,
    grading: f64,
    interface: Option<f64>,
    elements: usize,
) -> Vec<f64> {
    let rho = |s: f64| {
        let mut v = 1.0 + grading * (-(length - s) / layer).exp();
        if let Some(si) = interface {
            v += grading * (-(s - si).abs() / layer).exp();
        }
        v
    };
    let breaks: Vec<f64> = match interface {
        Some(si) => vec![0.0, si, length],
        None => vec![0.0, length],
    };
    // Cumulative integral of rho on a fine grid per segment (trapezoid rule).
    const FINE: usize = 4000;
    let segs: Vec<(Vec<f64>, Vec<f64>)> = breaks
        .windows(2)
        .map(|w| {
            let xs: Vec<f64> = (0..=FINE)
                .map(|k| w[0] + (w[1] - w[0]) * k as f64 / FINE as f64)
                .collect();
            let mut cum = vec![0.0; FINE + 1];
            for k in 1..=FINE {
                cum[k] = cum[k - 1] + 0.5 * (rho(xs[k]) + rho(xs[k - 1])) * (xs[k] - xs[k - 1]);
            }
            (xs, cum)
        })
        .collect();
    let total: f64 = segs.iter().map(|(_, c)| c[FINE]).sum();
    let mut counts: Vec<usize> = segs
        .iter()
        .map(|(_, c)| ((elements as f64 * c[FINE] / total).round() as usize).max(2))
        .collect();
    // Adjust the largest segment so the counts add up to `elements` (when possible).
    let sum: usize = counts.iter().sum();
    if sum != elements {
        let (imax, _) = counts.iter().enumerate().max_by_key(|(_, c)| **c).unwrap();
        let target = counts[imax] as isize + elements as isize - sum as isize;
        counts[imax] = target.max(2) as usize;
    }
    let mut nodes = vec![0.0];
    for (((xs, cum), &n), w) in segs.iter().zip(&counts).zip(breaks.windows(2)) {
        let end = cum[FINE];
        let mut k = 0;
        for j in 1..=n {
            if j == n {
                // The segment's end exactly, so the interface is a node bit for bit.
                nodes.push(w[1]);
                break;
            }
            let target = end * j as f64 / n as f64;
            while cum[k + 1] < target {
                k += 1;
            }
            let t = (target - cum[k]) / (cum[k + 1] - cum[k]);
            nodes.push(xs[k] + t * (xs[k + 1] - xs[k]));
        }
    }
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn awkward_interfaces_are_nodes_exactly() {
        for k in 1..200 {
            let si = 45.25 * 0.85 * (1.0 - 0.005 * k as f64);
            let nodes = graded_nodes(45.25 * 0.85, (45.25f64 * 0.5).sqrt(), 4.0, Some(si), 60);
            assert!(nodes.contains(&si), "interface {si}");
        }
    }

    #[test]
    fn interface_is_a_node_and_grading_refines_the_edge() {
        let nodes = graded_nodes(20.0, 5.0, 4.0, Some(8.0), 40);
        assert_eq!(nodes.len(), 41);
        assert!(nodes.contains(&8.0));
        assert_eq!(nodes[0], 0.0);
        assert_eq!(*nodes.last().unwrap(), 20.0);
        assert!(nodes.windows(2).all(|w| w[1] > w[0]));
        let first = nodes[1] - nodes[0];
        let last = nodes[40] - nodes[39];
        assert!(
            last < 0.5 * first,
            "edge element {last} vs pole element {first}"
        );
        let uniform = graded_nodes(20.0, 5.0, 0.0, None, 10);
        for (k, s) in uniform.iter().enumerate() {
            assert!((s - 2.0 * k as f64).abs() < 1e-9);
        }
    }
}
