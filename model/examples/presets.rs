//! Writes the study presets (`model::study::presets`) as JSON files into a directory:
//! `cargo run -p rattle-model --example presets -- DIR`.

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| ".".into());
    std::fs::create_dir_all(&dir).expect("creates the directory");
    for p in model::study::presets() {
        let path = format!("{dir}/{}.json", p.name);
        let json = serde_json::to_string_pretty(&p.spec).expect("serialises");
        std::fs::write(&path, json).expect("writes");
        println!("{path}: {}", p.description);
    }
}
