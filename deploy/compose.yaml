# One PostgreSQL, one API server without workers, two worker processes (docs/deployment.md).
#   docker compose -f deploy/compose.yaml up --build
# then open http://localhost:8080. Scale the workers with `--scale worker=N`.
name: rattle

x-rattle: &rattle
  build: { context: .., dockerfile: Dockerfile }
  image: rattle
  environment: &env
    RATTLE_DATABASE_URL: postgres://rattle:rattle@db:5432/rattle
    # The runs' Parquet files: one volume that the server and every worker mount, so that
    # a run's files are written once by its worker and read by the server.
    RATTLE_ARTIFACTS_DIR: /var/lib/rattle/artifacts
    RATTLE_LEASE: 30s
    RUST_LOG: info
  volumes:
    # Mounted on the image's data directory (owned by its `rattle` user, so the new
    # volume is too); the artifacts are in it.
    - shared:/var/lib/rattle
  depends_on:
    db: { condition: service_healthy }
  restart: unless-stopped

services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: rattle
      POSTGRES_PASSWORD: rattle
      POSTGRES_DB: rattle
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U rattle -d rattle"]
      interval: 2s
      retries: 30

  server:
    <<: *rattle
    command: ["serve", "--workers", "0"]
    environment:
      <<: *env
      RATTLE_KEEP_RESULTS: 90d
    ports:
      - "8080:8080"

  worker:
    <<: *rattle
    command: ["worker", "--threads", "2"]
    # The image's health check asks for HTTP, which a worker does not serve.
    healthcheck: { disable: true }
    deploy:
      replicas: 2
    # SIGTERM: runs that can finish within the grace period finish, the others go back
    # to the queue; docker waits a little longer than the grace before SIGKILL.
    stop_grace_period: 15s

volumes:
  pgdata:
  shared:
