//! The database migrations, compiled into the binary: `server/migrations/sqlite` and
//! `server/migrations/postgres`, one file per migration, named `VERSION_DESCRIPTION.sql`.
//!
//! sqlx's `migrate!` macro would embed them too, but it comes with sqlx's proc-macro crate,
//! which builds the SQLite and PostgreSQL drivers a second time for the compiler. Here each
//! file is an `include_str!` and [`Embedded`] turns the list into sqlx's [`Migration`]s the
//! way sqlx reads a directory (version and description from the file name, `-- no-transaction`
//! on the first line), so the checksums recorded in existing databases match. A test compares
//! both lists with what sqlx reads from the directories, so that a file added there and not
//! here fails it.

use sqlx::error::BoxDynError;
use sqlx::migrate::{Migration, MigrationSource, MigrationType};
use std::borrow::Cow;
use std::future::Future;
use std::pin::Pin;

/// One migration file: its name and its SQL.
type File = (&'static str, &'static str);

macro_rules! migration {
    ($dir:literal, $name:literal) => {
        (
            $name,
            include_str!(concat!("../../migrations/", $dir, "/", $name)),
        )
    };
}

/// The SQLite migrations, oldest first.
pub const SQLITE: Embedded = Embedded(&[
    migration!("sqlite", "20250101000000_simulations.sql"),
    migration!("sqlite", "20261216000000_summaries.sql"),
    migration!("sqlite", "20261216100000_studies.sql"),
    migration!("sqlite", "20261217000000_interruptions.sql"),
    migration!("sqlite", "20261218000000_leases.sql"),
    migration!("sqlite", "20261218100000_workers.sql"),
]);

/// The PostgreSQL migrations, oldest first.
pub const POSTGRES: Embedded = Embedded(&[
    migration!("postgres", "20261218000000_schema.sql"),
    migration!("postgres", "20261218100000_workers.sql"),
]);

/// A list of migration files compiled into the binary: the source that
/// [`Migrator::new`](sqlx::migrate::Migrator::new) takes.
#[derive(Debug, Clone, Copy)]
pub struct Embedded(&'static [File]);

/// The migration of file `name` with text `sql`, as sqlx's directory reader makes it.
fn migration(name: &'static str, sql: &'static str) -> Result<Migration, BoxDynError> {
    let stem = name
        .strip_suffix(".sql")
        .ok_or_else(|| format!("migration file {name:?} does not end in .sql"))?;
    let (version, description) = stem
        .split_once('_')
        .ok_or_else(|| format!("migration file {name:?} is not VERSION_DESCRIPTION.sql"))?;
    let version: i64 = version
        .parse()
        .map_err(|e| format!("migration file {name:?}: version {version:?}: {e}"))?;
    Ok(Migration::new(
        version,
        Cow::Owned(description.replace('_', " ")),
        MigrationType::Simple,
        Cow::Borrowed(sql),
        sql.starts_with("-- no-transaction"),
    ))
}

impl<'s> MigrationSource<'s> for Embedded {
    fn resolve(
        self,
    ) -> Pin<Box<dyn Future<Output = Result<Vec<Migration>, BoxDynError>> + Send + 's>> {
        let migrations = self.0.iter().map(|&(name, sql)| migration(name, sql));
        Box::pin(std::future::ready(migrations.collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sqlx::migrate::Migrator;
    use std::path::Path;

    /// What sqlx reads from a migrations directory, as comparable values.
    fn summary(m: &Migrator) -> Vec<(i64, String, bool, Vec<u8>, bool)> {
        m.iter()
            .map(|m| {
                let simple = m.migration_type == MigrationType::Simple;
                (
                    m.version,
                    m.description.to_string(),
                    simple,
                    m.checksum.to_vec(),
                    m.no_tx,
                )
            })
            .collect()
    }

    #[tokio::test]
    async fn the_embedded_migrations_are_those_of_the_directories() {
        for (dir, embedded) in [("sqlite", SQLITE), ("postgres", POSTGRES)] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("migrations")
                .join(dir);
            let read = Migrator::new(path.as_path()).await.unwrap();
            let ours = Migrator::new(embedded).await.unwrap();
            assert!(ours.iter().next().is_some(), "{dir}");
            assert_eq!(
                summary(&ours),
                summary(&read),
                "{dir}: embedded against the directory"
            );
        }
    }

    #[test]
    fn a_misnamed_file_is_an_error_that_names_it() {
        for name in ["1_a.txt", "schema.sql", "x1_a.sql"] {
            let e = migration(name, "SELECT 1").unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
        let m = migration("7_two_words.sql", "-- no-transaction\nSELECT 1").unwrap();
        assert_eq!(
            (m.version, &*m.description, m.no_tx),
            (7, "two words", true)
        );
    }
}
