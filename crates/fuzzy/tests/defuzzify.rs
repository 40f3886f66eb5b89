//! Defuzzification: exact centroid / bisector / maxima against hand-computed cases, fine sampling,
//! symmetries, and the convergence of the sampled centroid.

use fuzzy::{
    Aggregation, Defuzzifier, FiredTerm, Implication, MembershipFunction, OutputVariable, Term,
};
use proptest::prelude::*;

fn output(min: f64, max: f64, mfs: Vec<MembershipFunction>) -> OutputVariable {
    let terms = mfs
        .into_iter()
        .enumerate()
        .map(|(i, mf)| Term::new(format!("T{i}"), mf))
        .collect();
    OutputVariable::new("y", min, max, terms).unwrap()
}

fn fired(strengths: &[f64]) -> Vec<FiredTerm> {
    strengths
        .iter()
        .enumerate()
        .map(|(term, &strength)| FiredTerm { term, strength })
        .collect()
}

fn tri(a: f64, b: f64, c: f64) -> MembershipFunction {
    MembershipFunction::triangle(a, b, c).unwrap()
}

const MIN_MAX: (Implication, Aggregation) = (Implication::Min, Aggregation::Max);

#[test]
fn clipped_symmetric_triangle_has_centroid_at_its_peak() {
    let out = output(0.0, 2.0, vec![tri(0.0, 1.0, 2.0)]);
    for s in [1.0, 0.5, 0.1] {
        let f = fired(&[s]);
        let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
        assert!((agg.centroid().unwrap() - 1.0).abs() < 1e-15);
        let (area, _) = agg.exact_area_and_moment().unwrap();
        // Trapezoid of height s, bases 2 and 2 - 2 s.
        assert!((area - s * (2.0 + (2.0 - 2.0 * s)) / 2.0).abs() < 1e-15);
    }
}

#[test]
fn clipped_right_triangle_matches_the_closed_form() {
    // mu = min(h, 1 - x) on [0, 1]: area h - h^2/2, moment h (1-h)^2 / 2 + [x^2/2 - x^3/3] from 1-h to 1.
    let out = output(0.0, 1.0, vec![tri(0.0, 0.0, 1.0)]);
    for h in [1.0, 0.75, 0.5, 0.2] {
        let g = 1.0 - h;
        let area = h - h * h / 2.0;
        let moment = h * g * g / 2.0 + (1.0 / 6.0 - (g * g / 2.0 - g * g * g / 3.0));
        let c = out
            .aggregate(&fired(&[h]), MIN_MAX.0, MIN_MAX.1)
            .centroid()
            .unwrap();
        assert!(
            (c - moment / area).abs() < 1e-14,
            "h = {h}: {c} vs {}",
            moment / area
        );
    }
    // Unclipped: 1/3; bisector where (1 - b)^2 / 2 = 1/4.
    let f = fired(&[1.0]);
    let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
    assert!((agg.centroid().unwrap() - 1.0 / 3.0).abs() < 1e-15);
    assert!((agg.bisector().unwrap() - (1.0 - 0.5f64.sqrt())).abs() < 1e-14);
}

#[test]
fn overlapping_clipped_terms_cross_where_computed_by_hand() {
    // T0 = tri(0, 1, 2) at 1, T1 = tri(1, 2, 3) clipped at 0.5. Pieces: x on [0, 1], 2 - x on [1, 1.5],
    // 0.5 on [1.5, 2.5], 3 - x on [2.5, 3]: area 1.5, moment 17/8, centroid 17/12.
    let out = output(0.0, 3.0, vec![tri(0.0, 1.0, 2.0), tri(1.0, 2.0, 3.0)]);
    let f = fired(&[1.0, 0.5]);
    let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
    let (area, moment) = agg.exact_area_and_moment().unwrap();
    assert!((area - 1.5).abs() < 1e-15);
    assert!((moment - 17.0 / 8.0).abs() < 1e-14);
    assert!((agg.centroid().unwrap() - 17.0 / 12.0).abs() < 1e-15);
    // The crossing of the two clipped terms at 1.5 is a breakpoint.
    let pieces = agg.pieces().unwrap();
    assert!(
        pieces.iter().any(|p| (p.x1 - 1.5).abs() < 1e-15),
        "{pieces:?}"
    );
    // Maximum 1 only at x = 1.
    assert_eq!(agg.maxima(), Some((1.0, 1.0)));
    // Bisector: area left of 1 is 0.5, then 2 - x up to 1.5 adds 0.375, need 0.25 more: solve on [1, 1.5].
    // int_1^b (2 - x) dx = 0.25  ->  b = 2 - sqrt(0.5).
    assert!((agg.bisector().unwrap() - (2.0 - 0.5f64.sqrt())).abs() < 1e-14);

    // Both unclipped: symmetric about 1.5, crossing at 1.5 with degree 0.5.
    let f = fired(&[1.0, 1.0]);
    let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
    assert!((agg.centroid().unwrap() - 1.5).abs() < 1e-15);
    assert!((agg.exact_area_and_moment().unwrap().0 - 1.75).abs() < 1e-15);
    assert!((agg.bisector().unwrap() - 1.5).abs() < 1e-14);
    assert_eq!(agg.maxima(), Some((1.0, 2.0)));
    // Two separate maxima: the mean of maximum is the first plateau's (here the single point 1), as in
    // fuzzylite 6, not the midpoint of the smallest and largest maximiser.
    assert_eq!(agg.first_plateau(), Some((1.0, 1.0)));
    assert_eq!(agg.defuzzify(Defuzzifier::MeanOfMaximum), Some(1.0));
}

#[test]
fn vertical_edges_and_ignored_singletons_by_hand() {
    // rect [0, 1] at 0.8, tri(0.5, 1.5, 2.5) at 1, singleton at 2.9: mu = 0.8 on [0, 1], a jump down to 0.5,
    // x - 0.5 on [1, 1.5], 2.5 - x on [1.5, 2.5]. Area 67/40, moment 2/5 + 23/48 + 11/12.
    let out = output(
        0.0,
        3.0,
        vec![
            MembershipFunction::rectangle(0.0, 1.0).unwrap(),
            tri(0.5, 1.5, 2.5),
            MembershipFunction::singleton(2.9).unwrap(),
        ],
    );
    let f = fired(&[0.8, 1.0, 1.0]);
    let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
    let (area, moment) = agg.exact_area_and_moment().unwrap();
    assert!((area - 67.0 / 40.0).abs() < 1e-15);
    assert!((moment - (0.4 + 23.0 / 48.0 + 11.0 / 12.0)).abs() < 1e-15);
    assert!((agg.centroid().unwrap() - moment / area).abs() < 1e-15);
    assert_eq!(agg.maxima(), Some((1.5, 1.5)));
    // Half the area, 0.8375: 0.8 left of 1, then (b - 0.5)^2 / 2 - 1/8 = 0.0375.
    assert!((agg.bisector().unwrap() - (0.5 + 0.325f64.sqrt())).abs() < 1e-14);
}

/// A triangle's centroid is the mean of its corners, `(a + b + c) / 3`, whatever its edges' slopes
/// (product implication scales it, which moves no centroid), so near-vertical edges, which no
/// sampled reference resolves, are checked against the closed form.
#[test]
fn a_near_vertical_edge_has_the_triangles_centroid() {
    for (a, b, c) in [
        (0.0, 2.5637251582101948e-5, 0.05),
        (0.0, 0.05 - 1e-9, 0.05),
        (-3.0, -3.0 + 1e-12, 2.0),
        (1.0, 1.5, 1.5 + 1e-7),
    ] {
        let out = output(-6.0, 6.0, vec![tri(a, b, c)]);
        for strength in [0.05, 0.5, 1.0] {
            let f = fired(&[strength]);
            let agg = out.aggregate(&f, Implication::Product, Aggregation::Max);
            let expected = (a + b + c) / 3.0;
            let got = agg.centroid().unwrap();
            assert!(
                (got - expected).abs() < 1e-12 * (1.0 + expected.abs()),
                "tri({a}, {b}, {c}) at {strength}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn maxima_of_a_plateau() {
    let out = output(0.0, 2.0, vec![tri(0.0, 1.0, 2.0)]);
    let f = fired(&[0.5]);
    let agg = out.aggregate(&f, MIN_MAX.0, MIN_MAX.1);
    assert_eq!(agg.defuzzify(Defuzzifier::SmallestOfMaximum), Some(0.5));
    assert_eq!(agg.defuzzify(Defuzzifier::LargestOfMaximum), Some(1.5));
    assert_eq!(agg.defuzzify(Defuzzifier::MeanOfMaximum), Some(1.0));
}

#[test]
fn weighted_average_and_product_sum() {
    let out = output(0.0, 4.0, vec![tri(0.0, 1.0, 2.0), tri(1.0, 3.0, 4.0)]);
    let f = fired(&[0.25, 0.75]);
    let agg = out.aggregate(&f, Implication::Min, Aggregation::Max);
    assert!((agg.weighted_average().unwrap() - (0.25 * 1.0 + 0.75 * 3.0)).abs() < 1e-15);
    // Product implication + sum: centroid = sum s_k A_k c_k / sum s_k A_k with A_k, c_k of the triangles.
    let (a0, c0) = (1.0, 1.0);
    let (a1, c1) = (1.5, (1.0 + 3.0 + 4.0) / 3.0);
    let expect = (0.25 * a0 * c0 + 0.75 * a1 * c1) / (0.25 * a0 + 0.75 * a1);
    let c = out
        .aggregate(&f, Implication::Product, Aggregation::Sum)
        .centroid()
        .unwrap();
    assert!((c - expect).abs() < 1e-14, "{c} vs {expect}");
}

#[test]
fn nothing_fired_gives_none_or_the_default() {
    let out = output(0.0, 2.0, vec![tri(0.0, 1.0, 2.0)]);
    for d in [
        Defuzzifier::Centroid,
        Defuzzifier::Bisector,
        Defuzzifier::MeanOfMaximum,
        Defuzzifier::SmallestOfMaximum,
        Defuzzifier::LargestOfMaximum,
        Defuzzifier::WeightedAverage,
        Defuzzifier::SampledCentroid { resolution: 100 },
    ] {
        let o = out.clone().with_defuzzifier(d).unwrap();
        assert_eq!(o.defuzzify(&[], Implication::Min, Aggregation::Max), None);
        assert_eq!(
            o.defuzzify(&fired(&[0.0]), Implication::Min, Aggregation::Max),
            None
        );
        // Unknown term indices are ignored.
        assert_eq!(
            o.defuzzify(
                &[FiredTerm {
                    term: 9,
                    strength: 1.0
                }],
                Implication::Min,
                Aggregation::Max
            ),
            None
        );
        let o = o.with_default(Some(0.25)).unwrap();
        assert_eq!(
            o.defuzzify(&[], Implication::Min, Aggregation::Max),
            Some(0.25)
        );
    }
    // A term entirely outside the range has zero area there.
    let out = output(0.0, 1.0, vec![tri(2.0, 3.0, 4.0)])
        .with_default(Some(0.5))
        .unwrap();
    assert_eq!(
        out.defuzzify(&fired(&[1.0]), Implication::Min, Aggregation::Max),
        Some(0.5)
    );
}

#[test]
fn singletons_act_as_point_masses() {
    let out = output(
        -1.0,
        1.0,
        vec![
            MembershipFunction::singleton(-0.5).unwrap(),
            MembershipFunction::singleton(0.5).unwrap(),
        ],
    );
    let f = fired(&[0.25, 0.75]);
    let agg = out.aggregate(&f, Implication::Min, Aggregation::Max);
    assert!((agg.centroid().unwrap() - 0.25).abs() < 1e-15);
    assert_eq!(agg.maxima(), Some((0.5, 0.5)));
    assert!((agg.sampled_centroid(100).unwrap() - 0.25).abs() < 1e-15);
}

#[test]
fn non_piecewise_linear_terms_fall_back_to_sampling() {
    // Range symmetric about the mean, so the truncated tails balance.
    let out = output(
        -2.5,
        3.5,
        vec![MembershipFunction::gaussian(0.5, 0.5).unwrap()],
    );
    let f = fired(&[0.6]);
    let agg = out.aggregate(&f, Implication::Min, Aggregation::Max);
    assert!(!agg.is_piecewise_linear());
    assert!(agg.pieces().is_none());
    assert!((agg.centroid().unwrap() - 0.5).abs() < 1e-9);
    assert_eq!(
        agg.centroid(),
        agg.sampled_centroid(out.fallback_resolution())
    );
    // Sampled bisector of a symmetric aggregate: the centre.
    assert!((agg.bisector().unwrap() - 0.5).abs() < 1e-6);
    let (lo, hi) = agg.maxima().unwrap();
    assert!(lo < 0.5 && hi > 0.5 && (0.5 * (lo + hi) - 0.5).abs() < 1e-2);
}

#[test]
fn bad_defuzzifier_settings_are_rejected() {
    let out = output(0.0, 1.0, vec![tri(0.0, 0.5, 1.0)]);
    assert!(
        out.clone()
            .with_defuzzifier(Defuzzifier::SampledCentroid { resolution: 0 })
            .is_err()
    );
    assert!(out.clone().with_default(Some(f64::NAN)).is_err());
    assert!(out.clone().with_fallback_resolution(0).is_err());
    assert!(OutputVariable::new("y", 1.0, 0.0, vec![Term::new("a", tri(0.0, 0.5, 1.0))]).is_err());
    assert!(OutputVariable::new("y", 0.0, 1.0, vec![]).is_err());
    let dup = vec![
        Term::new("a", tri(0.0, 0.5, 1.0)),
        Term::new("a", tri(0.0, 0.5, 1.0)),
    ];
    assert!(matches!(
        OutputVariable::new("y", 0.0, 1.0, dup),
        Err(fuzzy::FuzzyError::DuplicateName { .. })
    ));
}

/// Up to 5 random continuous piecewise-linear terms inside [-5, 5] with random strengths. Every
/// sloped edge is at least 0.0025 wide, 40 sample spacings of the reference: an edge narrower than
/// one spacing is a step to the midpoint rule, whose error is then O(h) rather than O(h^2)
/// (`a_near_vertical_edge_has_the_triangles_centroid` covers those with a closed form).
fn random_terms() -> impl Strategy<Value = (Vec<MembershipFunction>, Vec<f64>)> {
    let term = prop_oneof![
        (-5.0..4.0f64, 0.05..4.0f64, 0.05..0.95f64).prop_map(|(a, w, t)| {
            let c = (a + w).min(5.0);
            tri(a, a + t * (c - a), c)
        }),
        (-5.0..3.0f64, 0.01..1.0f64, 0.0..1.0f64, 0.01..1.0f64).prop_map(|(a, l, c, r)| {
            MembershipFunction::trapezoid(a, a + l, a + l + c, a + l + c + r).unwrap()
        }),
        (-5.0..4.0f64, 0.05..2.0f64)
            .prop_map(|(a, w)| MembershipFunction::left_shoulder(a, a + w).unwrap()),
        (-5.0..4.0f64, 0.05..2.0f64).prop_map(|(a, w)| MembershipFunction::right_shoulder(
            a,
            a + w
        )
        .unwrap()),
    ];
    prop::collection::vec((term, 0.05..1.0f64), 1..6).prop_map(|v| v.into_iter().unzip())
}

/// Continuous terms at least 1 wide, so that 100 samples over [-6, 6] already resolve them. (A vertical
/// edge makes the midpoint error O(h) instead of O(h^2).)
fn wide_terms() -> impl Strategy<Value = (Vec<MembershipFunction>, Vec<f64>)> {
    let term = prop_oneof![
        (-5.0..3.0f64, 1.0..3.0f64, 0.1..0.9f64).prop_map(|(a, w, t)| tri(a, a + t * w, a + w)),
        (-5.0..2.0f64, 0.3..1.0f64, 0.3..1.0f64, 0.3..1.0f64).prop_map(|(a, l, c, r)| {
            MembershipFunction::trapezoid(a, a + l, a + l + c, a + l + c + r).unwrap()
        }),
    ];
    prop::collection::vec((term, 0.05..1.0f64), 1..6).prop_map(|v| v.into_iter().unzip())
}

fn settings() -> impl Strategy<Value = (Implication, Aggregation)> {
    prop_oneof![
        Just((Implication::Min, Aggregation::Max)),
        Just((Implication::Product, Aggregation::Max)),
        Just((Implication::Min, Aggregation::Sum)),
        Just((Implication::Product, Aggregation::Sum)),
        Just((Implication::Min, Aggregation::BoundedSum)),
        Just((Implication::Product, Aggregation::BoundedSum)),
    ]
}

/// Simpson-free reference: the midpoint rule with a very fine grid (error ~ 1e-10 of the range here).
fn reference_centroid(
    out: &OutputVariable,
    f: &[FiredTerm],
    imp: Implication,
    agg: Aggregation,
) -> f64 {
    out.aggregate(f, imp, agg)
        .sampled_centroid(200_000)
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn exact_centroid_matches_fine_sampling((mfs, s) in random_terms(), (imp, agg) in settings()) {
        let out = output(-6.0, 6.0, mfs);
        let f = fired(&s);
        let a = out.aggregate(&f, imp, agg);
        let exact = a.centroid().unwrap();
        let reference = reference_centroid(&out, &f, imp, agg);
        prop_assert!((exact - reference).abs() < 1e-6, "exact {exact} vs sampled {reference}");
        // The pieces reproduce the pointwise aggregate.
        for p in a.pieces().unwrap() {
            let mid = 0.5 * (p.x0 + p.x1);
            if p.x1 > p.x0 {
                prop_assert!((a.degree(mid) - 0.5 * (p.m0 + p.m1)).abs() < 1e-9, "piece {p:?} vs {}", a.degree(mid));
            }
        }
    }

    /// A term listed twice goes through the general (vertex-walking) path, a term listed once through the
    /// variable's precomputed table; with max aggregation, or product implication, both must agree.
    #[test]
    fn precomputed_table_and_general_path_agree((mfs, s) in random_terms(), imp in prop_oneof![Just(Implication::Min), Just(Implication::Product)], frac in 0.0..1.0f64) {
        let out = output(-6.0, 6.0, mfs);
        let once = fired(&s);
        let agg = Aggregation::Max;
        let mut twice = once.clone();
        twice.push(FiredTerm { term: 0, strength: s[0] * frac });
        let a = out.aggregate(&once, imp, agg);
        let b = out.aggregate(&twice, imp, agg);
        let (ca, cb) = (a.centroid().unwrap(), b.centroid().unwrap());
        prop_assert!((ca - cb).abs() < 1e-12, "{ca} vs {cb}");
        let (ba, bb) = (a.bisector().unwrap(), b.bisector().unwrap());
        prop_assert!((ba - bb).abs() < 1e-12, "{ba} vs {bb}");
    }

    #[test]
    fn exact_bisector_splits_the_area((mfs, s) in random_terms(), (imp, agg) in settings()) {
        let out = output(-6.0, 6.0, mfs);
        let f = fired(&s);
        let a = out.aggregate(&f, imp, agg);
        let b = a.bisector().unwrap();
        let pieces = a.pieces().unwrap();
        let total: f64 = pieces.iter().map(|p| p.area()).sum();
        // Area left of b from the pieces, cutting the piece that contains b.
        let left: f64 = pieces.iter().map(|p| {
            if p.x1 <= b { p.area() } else if p.x0 >= b { 0.0 } else {
                let mb = p.m0 + (p.m1 - p.m0) * (b - p.x0) / (p.x1 - p.x0);
                0.5 * (b - p.x0) * (p.m0 + mb)
            }
        }).sum();
        prop_assert!((left - 0.5 * total).abs() < 1e-9 * total.max(1.0), "left {left} of {total}");
    }

    #[test]
    fn centroid_lies_in_the_support_of_the_fired_terms((mfs, s) in random_terms(), (imp, agg) in settings()) {
        let lo = mfs.iter().map(|m| m.support().0).fold(f64::INFINITY, f64::min).max(-6.0);
        let hi = mfs.iter().map(|m| m.support().1).fold(f64::NEG_INFINITY, f64::max).min(6.0);
        let out = output(-6.0, 6.0, mfs);
        let c = out.aggregate(&fired(&s), imp, agg).centroid().unwrap();
        prop_assert!(c >= lo && c <= hi, "{c} outside [{lo}, {hi}]");
    }

    #[test]
    fn centroid_follows_shifts_scales_and_mirrors(
        (mfs, s) in random_terms(),
        (imp, agg) in settings(),
        scale in prop_oneof![0.1..5.0f64, -5.0..-0.1f64],
        offset in -10.0..10.0f64,
    ) {
        let out = output(-6.0, 6.0, mfs.clone());
        let moved: Vec<MembershipFunction> = mfs.iter().map(|m| m.transformed(scale, offset).unwrap()).collect();
        let (a, b) = (scale * -6.0 + offset, scale * 6.0 + offset);
        let out_moved = output(a.min(b), a.max(b), moved);
        let f = fired(&s);
        // Not the mean of maximum: it takes the first plateau, which a mirror turns into the last one, and
        // which of two plateaus of equal height comes first can flip with the rounding of the transform.
        for d in [Defuzzifier::Centroid, Defuzzifier::Bisector, Defuzzifier::WeightedAverage] {
            let c = out.aggregate(&f, imp, agg).defuzzify(d).unwrap();
            let cm = out_moved.aggregate(&f, imp, agg).defuzzify(d).unwrap();
            prop_assert!((scale * c + offset - cm).abs() < 1e-9 * (1.0 + scale.abs() * 6.0 + offset.abs()), "{d:?}: {} vs {cm}", scale * c + offset);
        }
    }

    #[test]
    fn sampled_centroid_converges_like_h_squared((mfs, s) in wide_terms(), (imp, agg) in settings()) {
        let out = output(-6.0, 6.0, mfs);
        let f = fired(&s);
        let a = out.aggregate(&f, imp, agg);
        let exact = a.centroid().unwrap();
        // The midpoint rule's error on a continuous piecewise-linear mu comes from the kinks: a kink of slope
        // jump D costs at most |D| h^2 / 8 in int mu, and |x D| h^2 / 8 in int x mu, whose quadratic pieces
        // add (b - a) h^2 max|slope| / 12. So |error| <= K h^2 with K from the exact pieces; an O(h) defect
        // would break the bound as h shrinks.
        let pieces = a.pieces().unwrap();
        let (area, _) = a.exact_area_and_moment().unwrap();
        let slope = |p: &fuzzy::Piece| if p.x1 > p.x0 { (p.m1 - p.m0) / (p.x1 - p.x0) } else { 0.0 };
        let (mut kinks_a, mut kinks_m, mut max_slope) = (0.0, 0.0, 0.0f64);
        let mut prev: Option<fuzzy::Piece> = None;
        for p in &pieces {
            let s1 = slope(p);
            max_slope = max_slope.max(s1.abs());
            let (s0, gap) = match prev {
                Some(q) if q.x1 == p.x0 => (slope(&q), false),
                Some(q) => {
                    // A zero gap: kinks at both of its ends.
                    let d = slope(&q).abs();
                    kinks_a += d;
                    kinks_m += (q.x1 * d).abs();
                    (0.0, true)
                }
                None => (0.0, p.x0 > -6.0),
            };
            if prev.is_some() || gap {
                let d = (s1 - s0).abs();
                kinks_a += d;
                kinks_m += (p.x0 * d).abs();
            }
            prev = Some(*p);
        }
        if let Some(q) = prev && q.x1 < 6.0 {
            let d = slope(&q).abs();
            kinks_a += d;
            kinks_m += (q.x1 * d).abs();
        }
        let e_area = kinks_a / 8.0;
        let width = 12.0; // the output range [-6, 6]
        let e_moment = kinks_m / 8.0 + width * max_slope / 12.0;
        let k = (e_moment + exact.abs() * e_area) / (0.5 * area);
        for n0 in [400usize, 800, 1600, 3200, 6400] {
            for n in n0..n0 + 8 {
                let h = 12.0 / n as f64;
                let err = (a.sampled_centroid(n).unwrap() - exact).abs();
                prop_assert!(err <= k * h * h + 1e-13, "n = {n}: error {err} > {k} h^2 = {}", k * h * h);
            }
        }
    }
}

#[test]
fn huge_ranges_give_the_scaled_centroid_not_nan() {
    // The same triangles on [-1, 1] and scaled by 1e160: the centroid scales with them (x^2 would overflow
    // near 1e154 if the moment were integrated in x).
    let small = output(-1.0, 1.0, vec![tri(-1.0, -0.5, 0.0), tri(-0.2, 0.3, 1.0)]);
    let s = 1e160;
    let huge = output(
        -s,
        s,
        vec![tri(-s, -0.5 * s, 0.0), tri(-0.2 * s, 0.3 * s, s)],
    );
    let f = fired(&[0.4, 0.9]);
    let c = small
        .aggregate(&f, MIN_MAX.0, MIN_MAX.1)
        .centroid()
        .unwrap();
    let ch = huge.aggregate(&f, MIN_MAX.0, MIN_MAX.1).centroid().unwrap();
    assert!(ch.is_finite(), "{ch}");
    assert!((ch / s - c).abs() < 1e-12, "{} vs {c}", ch / s);
    assert!(
        OutputVariable::new(
            "y",
            -1e301,
            1e301,
            vec![Term::new("t", tri(-1.0, 0.0, 1.0))]
        )
        .is_err()
    );
}
