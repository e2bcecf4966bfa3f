//! Regenerate the synthetic field campaign in `data/field/` (deterministic: the same files bit
//! for bit), rectify it with the study's three camera options and write the rectified barrel
//! points, wave heights, poses and a comparison of the options.
//!
//! `cargo run --release --example make_field_campaign [-- OUT_DIR]` (default `data/field`).

use std::path::PathBuf;

use surfbreak::photogrammetry::field_campaign::{
    CameraOption, CampaignSpec, barrel_table_csv, campaign_files, fit_barrel_table, generate,
    rectification_files, rectify_campaign, summarise, summary_csv, write_files,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/field"));
    /* Generate */
    let campaign = generate(&CampaignSpec::default());
    write_files(&dir, &campaign_files(&campaign))?;
    eprintln!(
        "wrote {} frames to {}",
        campaign.frames.len(),
        dir.display()
    );
    /* Rectify with the three camera options */
    let mut rows = Vec::new();
    for option in CameraOption::ALL {
        let rect = rectify_campaign(&campaign, option)?;
        write_files(&dir, &rectification_files(&rect))?;
        /* Fit the cubic to each wave's rectified barrel: the field barrel table */
        let table = fit_barrel_table(&rect)?;
        write_files(
            &dir,
            &[(
                format!("rectified/{}/barrels.csv", option.name()),
                barrel_table_csv(&table),
            )],
        )?;
        let s = summarise(&campaign, &rect);
        eprintln!("{s:?}");
        rows.push(s);
    }
    write_files(
        &dir,
        &[("rectified/summary.csv".into(), summary_csv(&rows))],
    )?;
    print!("{}", summary_csv(&rows));
    Ok(())
}
