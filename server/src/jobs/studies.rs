//! The study tables: a study and its members, stored in one transaction before the
//! submission is answered (each member a simulation job, so the workers, restarts and share
//! links treat members like any run).

use super::store::{Status, Store, now_ms};
use super::{config_hash, new_id};
use std::collections::HashMap;

/// A study as stored.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredStudy {
    /// Random id.
    pub id: String,
    /// Its name.
    pub name: String,
    /// The request, JSON.
    pub spec: String,
    /// The members' rattle ratios, JSON.
    pub margins: String,
    /// Whether it was cancelled.
    pub cancelled: bool,
    /// Submission time, ms since the epoch.
    pub created_at: i64,
}

/// A member as stored, with its simulation's status.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredMember {
    /// Position in the study.
    pub index: i64,
    /// Parameter path -> value, JSON.
    pub parameters: String,
    /// Its simulation job.
    pub simulation_id: String,
    /// That job's status.
    pub status: Status,
    /// Its metrics (JSON), once read from its summary.
    pub metrics: Option<String>,
}

/// A member to store: its parameters (JSON) and validated configuration (JSON).
#[derive(Debug, Clone)]
pub struct NewMember {
    /// Parameter path -> value, JSON.
    pub parameters: String,
    /// The canonical configuration JSON (as a simulation submission stores it).
    pub config: String,
}

/// What [`Store::insert_study`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct InsertedStudy {
    /// The study's id.
    pub id: String,
    /// Members queued as new simulation jobs.
    pub queued: usize,
    /// Members that reuse a job of the same configuration (queued, running or succeeded).
    pub reused: usize,
}

impl Store {
    /// Stores a study and its members in one transaction: each member reuses a live job
    /// (queued, running or succeeded) of the same configuration and model version, or
    /// becomes a new queued job.
    pub async fn insert_study(
        &self,
        name: &str,
        kind: &str,
        spec: &str,
        margins: &str,
        members: &[NewMember],
    ) -> Result<InsertedStudy, sqlx::Error> {
        let id = new_id().map_err(|e| sqlx::Error::Protocol(e.to_string()))?;
        let now = now_ms();
        let version = model::MODEL_VERSION;
        let mut tx = self.pool().begin().await?;
        sqlx::query(
            "INSERT INTO studies (id, name, kind, spec, member_count, margins, cancelled, \
             created_at) VALUES ($1, $2, $3, $4, $5, $6, 0, $7)",
        )
        .bind(&id)
        .bind(name)
        .bind(kind)
        .bind(spec)
        .bind(members.len() as i64)
        .bind(margins)
        .bind(now)
        .execute(&mut *tx)
        .await?;
        let (mut queued, mut reused) = (0, 0);
        let mut by_hash: HashMap<String, String> = HashMap::new();
        for (index, m) in members.iter().enumerate() {
            let hash = config_hash(version, &m.config);
            let existing = match by_hash.get(&hash) {
                Some(sim) => Some(sim.clone()),
                None => {
                    sqlx::query_scalar::<_, String>(
                        "SELECT id FROM simulations WHERE config_hash = $1 AND \
                         status IN ('queued', 'running', 'succeeded') \
                         ORDER BY CASE status WHEN 'succeeded' THEN 0 ELSE 1 END, created_at \
                         LIMIT 1",
                    )
                    .bind(&hash)
                    .fetch_optional(&mut *tx)
                    .await?
                }
            };
            let simulation_id = match existing {
                Some(sim) => {
                    reused += 1;
                    sim
                }
                None => {
                    let sim = new_id().map_err(|e| sqlx::Error::Protocol(e.to_string()))?;
                    sqlx::query(
                        "INSERT INTO simulations (id, status, config, config_hash, \
                         model_version, progress, attempts, created_at) \
                         VALUES ($1, 'queued', $2, $3, $4, 0, 0, $5)",
                    )
                    .bind(&sim)
                    .bind(&m.config)
                    .bind(&hash)
                    .bind(version)
                    .bind(now)
                    .execute(&mut *tx)
                    .await?;
                    queued += 1;
                    sim
                }
            };
            by_hash.insert(hash, simulation_id.clone());
            sqlx::query(
                "INSERT INTO study_members (study_id, idx, parameters, simulation_id) \
                 VALUES ($1, $2, $3, $4)",
            )
            .bind(&id)
            .bind(index as i64)
            .bind(&m.parameters)
            .bind(&simulation_id)
            .execute(&mut *tx)
            .await?;
        }
        if queued > 0 {
            // Delivered to the listening workers at the commit.
            self.announce(&mut *tx).await?;
        }
        tx.commit().await?;
        Ok(InsertedStudy { id, queued, reused })
    }

    /// The study with this id.
    pub async fn study(&self, id: &str) -> Result<Option<StoredStudy>, sqlx::Error> {
        let row: Option<(String, String, String, String, i64, i64)> = sqlx::query_as(
            "SELECT id, name, spec, margins, cancelled, created_at FROM studies WHERE id = $1",
        )
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        Ok(row.map(
            |(id, name, spec, margins, cancelled, created_at)| StoredStudy {
                id,
                name,
                spec,
                margins,
                cancelled: cancelled != 0,
                created_at,
            },
        ))
    }

    /// The members of a study in order, with their jobs' status.
    pub async fn study_members(&self, id: &str) -> Result<Vec<StoredMember>, sqlx::Error> {
        let rows: Vec<(i64, String, String, String, Option<String>)> = sqlx::query_as(
            "SELECT m.idx, m.parameters, m.simulation_id, s.status, m.metrics \
             FROM study_members m JOIN simulations s ON s.id = m.simulation_id \
             WHERE m.study_id = $1 ORDER BY m.idx",
        )
        .bind(id)
        .fetch_all(self.pool())
        .await?;
        rows.into_iter()
            .map(|(index, parameters, simulation_id, status, metrics)| {
                Ok(StoredMember {
                    index,
                    parameters,
                    simulation_id,
                    status: Status::from_column(&status)?,
                    metrics,
                })
            })
            .collect()
    }

    /// Keeps a member's metrics (JSON) read from its summary.
    pub async fn set_member_metrics(
        &self,
        study: &str,
        index: i64,
        metrics: &str,
    ) -> Result<(), sqlx::Error> {
        sqlx::query("UPDATE study_members SET metrics = $1 WHERE study_id = $2 AND idx = $3")
            .bind(metrics)
            .bind(study)
            .bind(index)
            .execute(self.pool())
            .await
            .map(|_| ())
    }

    /// Marks a study cancelled and cancels its queued members that no other study or
    /// submission shares; returns the number of members cancelled.
    pub async fn cancel_study(&self, id: &str) -> Result<u64, sqlx::Error> {
        let mut tx = self.pool().begin().await?;
        sqlx::query("UPDATE studies SET cancelled = 1 WHERE id = $1")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        let done = sqlx::query(
            "UPDATE simulations SET status = 'cancelled', finished_at = $2 \
             WHERE status = 'queued' AND id IN \
             (SELECT simulation_id FROM study_members WHERE study_id = $1) \
             AND id NOT IN (SELECT simulation_id FROM study_members WHERE study_id <> $1) \
             AND idempotency_key IS NULL",
        )
        .bind(id)
        .bind(now_ms())
        .execute(&mut *tx)
        .await?
        .rows_affected();
        tx.commit().await?;
        Ok(done)
    }
}
