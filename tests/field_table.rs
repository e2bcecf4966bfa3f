//! Issue 8: the rectified field barrel table reproduces the generating barrels within the
//! uncertainty it reports (synthetic campaign of `data/field/`, fitted with `barrel::fit_barrel`).

use surfbreak::photogrammetry::field_campaign::{
    CameraOption, CampaignSpec, fit_barrel_table, generate, rectify_campaign,
};

/// Width of a Longuet-Higgins loop from its b (BRIEF section 7): w = 2 (4/3) sqrt(2/3) b.
fn loop_width_m(b_m: f64) -> f64 {
    2.0 * (4.0 / 3.0) * (2.0f64 / 3.0).sqrt() * b_m
}

#[test]
fn issue_8_field_barrel_table_reproduces_the_generating_barrels() {
    let campaign = generate(&CampaignSpec::default());
    for option in [CameraOption::MeanPosition, CameraOption::FixedEstimate] {
        let rect = rectify_campaign(&campaign, option).unwrap();
        let table = fit_barrel_table(&rect).unwrap();
        // Nine waves of BRIEF section 7 carry barrels.
        assert_eq!(table.len(), 9, "{option:?}");
        let (mut worst_l, mut worst_w, mut worst_t) = (0.0f64, 0.0f64, 0.0f64);
        for row in &table {
            let truth = campaign
                .waves
                .iter()
                .find(|w| w.wave == row.wave)
                .and_then(|w| w.barrel)
                .expect("a generating barrel for every fitted wave");
            let [sl, sw, st] = row
                .barrel
                .sigma
                .expect("the fit reports standard deviations");
            // Normalised errors: |fit - truth| / sigma. With Gaussian pixel noise, a correct
            // uncertainty puts 99.7 % of them under 3 (54 draws here: nine waves x three
            // quantities x two options). The fit's sigma comes from the scatter of the points
            // about the cubic only; the pose error, which moves all of a frame's points together,
            // is not in it, so the bound is 4 sigma. Measured worst: l 2.5, w 3.5, theta 1.8.
            let el = (row.barrel.length_m - 6.0 * truth.a_m).abs() / sl;
            let ew = (row.barrel.width_m - loop_width_m(truth.b_m)).abs() / sw;
            let et = (row.barrel.theta_deg - truth.theta_deg).abs() / st;
            worst_l = worst_l.max(el);
            worst_w = worst_w.max(ew);
            worst_t = worst_t.max(et);
            assert!(
                el < 4.0 && ew < 4.0 && et < 4.0,
                "{option:?} wave {}: l {:.3} vs {:.3} (sigma {sl:.3}), w {:.3} vs {:.3} (sigma {sw:.3}), \
                 theta {:.2} vs {:.2} (sigma {st:.2})",
                row.wave,
                row.barrel.length_m,
                6.0 * truth.a_m,
                row.barrel.width_m,
                loop_width_m(truth.b_m),
                row.barrel.theta_deg,
                truth.theta_deg
            );
            // The fitted wave height against the generating one, within 3.5 of its sigma.
            let wave = campaign.waves.iter().find(|w| w.wave == row.wave).unwrap();
            let (h, sh) = row.height_m;
            assert!(
                (h - wave.height_m).abs() < 3.5 * sh,
                "wave {}: H {h} vs {}",
                row.wave,
                wave.height_m
            );
        }
        eprintln!(
            "{option:?}: worst |error|/sigma: l {worst_l:.2}, w {worst_w:.2}, theta {worst_t:.2}"
        );
    }
}
