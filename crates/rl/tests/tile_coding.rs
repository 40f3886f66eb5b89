//! Tile coding: the active features of a point, their count and range, and generalisation.

use proptest::prelude::*;
use rl::{Activation, RlError, TileCoder, TileDimension};

fn coder(tilings: usize) -> TileCoder {
    TileCoder::new(
        vec![
            TileDimension {
                lo: -1.2,
                hi: 0.5,
                intervals: 8,
            },
            TileDimension {
                lo: -0.07,
                hi: 0.07,
                intervals: 8,
            },
            TileDimension {
                lo: -std::f64::consts::PI,
                hi: std::f64::consts::PI,
                intervals: 4,
            },
        ],
        tilings,
    )
    .unwrap()
}

/// A point of the coder's box, possibly a little outside it (to exercise the clamping).
fn point() -> impl Strategy<Value = Vec<f64>> {
    (-1.5..0.8f64, -0.1..0.1f64, -4.0..4.0f64).prop_map(|(a, b, c)| vec![a, b, c])
}

proptest! {
    #[test]
    fn a_point_activates_one_feature_per_tiling_all_in_range(x in point(), tilings in 1usize..=16) {
        let coder = coder(tilings);
        let active = coder.active(&x).unwrap();
        prop_assert_eq!(active.len(), tilings);
        prop_assert!(active.iter().all(|&i| i < coder.feature_count()));
        // Tiling t owns its own block of indices, so they increase strictly.
        prop_assert!(active.windows(2).all(|w| w[0] < w[1]));
        let block = coder.feature_count() / tilings;
        for (t, &i) in active.iter().enumerate() {
            prop_assert_eq!(i / block, t);
        }
    }

    #[test]
    fn nearby_points_share_most_tiles(x in point(), dx in -1.0..1.0f64) {
        let coder = coder(8);
        // A step of an eighth of a tile width in the first feature changes at most one tiling's tile
        // in that dimension (the displacements are an eighth of a tile apart).
        let width = 1.7 / 8.0;
        let mut y = x.clone();
        y[0] += dx * width / 8.0;
        let a = coder.active(&x).unwrap();
        let b = coder.active(&y).unwrap();
        let shared = a.iter().zip(&b).filter(|(p, q)| p == q).count();
        prop_assert!(shared >= 7, "shared {shared} of 8");
    }

    #[test]
    fn values_outside_the_range_clamp_to_the_edge(x in point(), beyond in 0.0..10.0f64) {
        let coder = coder(4);
        let mut edge = x.clone();
        edge[1] = 0.07;
        let mut far = x.clone();
        far[1] = 0.07 + beyond;
        prop_assert_eq!(coder.active(&edge).unwrap(), coder.active(&far).unwrap());
    }
}

#[test]
fn far_points_share_no_tile() {
    let coder = coder(8);
    let a = coder.active(&[-1.2, -0.07, 0.0]).unwrap();
    let b = coder.active(&[0.5, 0.07, 0.0]).unwrap();
    assert!(a.iter().zip(&b).all(|(p, q)| p != q));
}

#[test]
fn feature_count_is_tilings_times_the_grown_grid() {
    // (8 + 1) x (8 + 1) x (4 + 1) tiles per tiling.
    assert_eq!(coder(8).feature_count(), 8 * 9 * 9 * 5);
}

#[test]
fn the_activation_weighs_each_tile_one_over_tilings() {
    let eight = coder(8);
    let Activation::Fuzzy(fuzzy) = eight.activation(&[0.0, 0.0, 0.0]).unwrap() else {
        panic!("8 tilings give a fuzzy activation");
    };
    assert_eq!(fuzzy.pairs().len(), 8);
    assert!(fuzzy.pairs().iter().all(|&(_, w)| w == 0.125));
    assert!(matches!(
        coder(1).activation(&[0.0, 0.0, 0.0]).unwrap(),
        Activation::Crisp(_)
    ));
}

#[test]
fn displacements_are_asymmetric() {
    // With uniform displacements every tiling would move the same in both dimensions; with 1, 3 the
    // second dimension's tile boundaries are shifted by three times as much, so a diagonal move across
    // one tiling's corner does not cross the others' corners at the same point.
    let coder = TileCoder::new(
        vec![
            TileDimension {
                lo: 0.0,
                hi: 1.0,
                intervals: 1,
            },
            TileDimension {
                lo: 0.0,
                hi: 1.0,
                intervals: 1,
            },
        ],
        4,
    )
    .unwrap();
    // Tiling 1 is displaced by 1/4 in x and 3/4 in y: (0.8, 0.3) is in tile (1, 1) of it, while
    // (0.3, 0.8) is in tile (0, 1).
    let a = coder.active(&[0.8, 0.3]).unwrap();
    let b = coder.active(&[0.3, 0.8]).unwrap();
    assert_eq!(a[1] % 4, 3);
    assert_eq!(b[1] % 4, 1);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let coder = coder(4);
    assert!(matches!(
        coder.active(&[f64::NAN, 0.0, 0.0]),
        Err(RlError::InvalidParameter {
            name: "feature",
            ..
        })
    ));
    assert!(matches!(
        coder.active(&[0.0, 0.0]),
        Err(RlError::LengthMismatch { .. })
    ));
    let d = |lo, hi, intervals| TileDimension { lo, hi, intervals };
    assert!(matches!(TileCoder::new(vec![], 4), Err(RlError::Empty(_))));
    assert!(matches!(
        TileCoder::new(vec![d(1.0, 0.0, 4)], 4),
        Err(RlError::InvalidBounds { .. })
    ));
    assert!(matches!(
        TileCoder::new(vec![d(0.0, f64::INFINITY, 4)], 4),
        Err(RlError::InvalidBounds { .. })
    ));
    assert!(matches!(
        TileCoder::new(vec![d(0.0, 1.0, 0)], 4),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        TileCoder::new(vec![d(0.0, 1.0, 4)], 0),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        TileCoder::new(vec![d(0.0, 1.0, 1 << 20); 3], 2),
        Err(RlError::InvalidShape { .. })
    ));
}

#[test]
fn a_coder_round_trips_through_serde_and_refuses_a_corrupt_one() {
    let coder = coder(8);
    let bytes = bincode::serde::encode_to_vec(&coder, bincode::config::standard()).unwrap();
    let (back, _): (TileCoder, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    assert_eq!(back, coder);
    let bad = TileCoder::new(
        vec![TileDimension {
            lo: 0.0,
            hi: 1.0,
            intervals: 2,
        }],
        2,
    )
    .unwrap();
    let mut bytes = bincode::serde::encode_to_vec(&bad, bincode::config::standard()).unwrap();
    // The last byte is the tilings count (varint 2); zero tilings must be refused.
    *bytes.last_mut().unwrap() = 0;
    let decoded: Result<(TileCoder, usize), _> =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard());
    assert!(decoded.is_err());
}
