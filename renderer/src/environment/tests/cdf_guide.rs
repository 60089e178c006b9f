//! Tests of `environment/cdf_guide.rs`.

use super::*;
use crate::reference::test_support::SplitMix64;

/// Normalized CDFs of awkward shapes: flat runs (zero bins), one bin
/// holding nearly everything, a ramp, two bins, and random weights.
pub(crate) fn awkward_tables() -> Vec<Vec<f32>> {
    let normalize = |weights: &[f64]| -> Vec<f32> {
        let total: f64 = weights.iter().sum();
        let mut sum = 0.0;
        let mut cdf = vec![0.0_f32];
        for w in weights {
            sum += w;
            cdf.push((sum / total) as f32);
        }
        cdf
    };
    let mut random = SplitMix64(26);
    let mut tables = vec![
        normalize(&[1.0, 1.0]),
        normalize(&[0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0e-7, 0.0]),
        normalize(&[1.0e-9; 512]),
        normalize(
            &(0..512)
                .map(|i| f64::from(i) * f64::from(i))
                .collect::<Vec<_>>(),
        ),
    ];
    let mut spike = vec![1.0e-6; 257];
    spike[100] = 1.0e6;
    tables.push(normalize(&spike));
    tables.push(normalize(
        &(0..333)
            .map(|_| {
                let u = random.unit();
                if u < 0.3 { 0.0 } else { u.powi(8) }
            })
            .collect::<Vec<_>>(),
    ));
    tables
}

/// Numbers to invert: random ones, every cell's edges and their f32
/// neighbours, and the entries of the table itself.
pub(crate) fn probes_of(cdf: &[f32], random: &mut SplitMix64) -> Vec<f32> {
    let cells = (cdf.len() - 1) as f32;
    let mut xs: Vec<f32> = (0..4000).map(|_| random.unit() as f32).collect();
    for j in 0..cdf.len() {
        let edge = j as f32 / cells;
        xs.extend([edge, edge.next_down(), edge.next_up()]);
    }
    for c in cdf {
        xs.extend([*c, c.next_down(), c.next_up()]);
    }
    xs.retain(|x| (0.0..1.0).contains(x));
    xs
}

#[test]
fn the_guided_search_finds_the_bin_of_the_full_search() {
    let mut random = SplitMix64(5);
    for cdf in awkward_tables() {
        let guide = cdf_guide(&cdf);
        assert_eq!(guide.len(), cdf.len());
        for x in probes_of(&cdf, &mut random) {
            assert_eq!(
                guided_bin(&cdf, &guide, x),
                full_bin(&cdf, x),
                "x = {x:e} in a table of {} entries",
                cdf.len()
            );
        }
    }
}

#[test]
fn guides_follow_their_tables_layout() {
    let tables = awkward_tables();
    let lengths: Vec<usize> = tables.iter().map(Vec::len).collect();
    let joined: Vec<f32> = tables.concat();
    let guides = cdf_guides(&joined, lengths.iter().copied());
    assert_eq!(guides.len(), joined.len());
    let mut start = 0;
    for table in &tables {
        assert_eq!(guides[start..start + table.len()], cdf_guide(table)[..]);
        start += table.len();
    }
    assert!(cdf_guide(&[]).is_empty() && cdf_guide(&[1.0]).is_empty());
}
