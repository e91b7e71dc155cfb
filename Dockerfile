# syntax=docker/dockerfile:1
#
# The rattle service: `docker build -t rattle .` then
#   docker run -p 8080:8080 -v rattle-data:/var/lib/rattle rattle
# Configuration by environment variables (RATTLE_*; see docs/service.md).

ARG RUST_VERSION=1.95
ARG DEBIAN_RELEASE=bookworm

# ---- page assets: uPlot from npm, by the lockfile --------------------------------------
FROM node:20-${DEBIAN_RELEASE}-slim AS web
WORKDIR /web
COPY web/package.json web/package-lock.json web/vendor.mjs ./
RUN npm ci --no-audit --no-fund

# ---- build ---------------------------------------------------------------------------
FROM rust:${RUST_VERSION}-slim-${DEBIAN_RELEASE} AS build
WORKDIR /src
COPY . .
# The registry and target directories are cache mounts: rebuilds only compile what changed.
# The binary is copied out of the cache mount so that the next stage can see it. The page
# (web/) is optional at build time: without it the server answers a clear 404 for it.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked -p rattle-server --bin rattle \
    && install -D -m 0755 target/release/rattle /out/rattle \
    && mkdir -p web && cp -r web /out/web \
    && rm -rf /out/web/node_modules /out/web/tests /out/web/test-results

# ---- runtime ---------------------------------------------------------------------------
FROM debian:${DEBIAN_RELEASE}-slim AS runtime
# curl only for the health check.
RUN apt-get update \
    && apt-get install -y --no-install-recommends curl \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 rattle \
    && useradd --system --uid 10001 --gid rattle --home-dir /var/lib/rattle \
       --shell /usr/sbin/nologin rattle \
    && install -d -o rattle -g rattle -m 0750 /var/lib/rattle

COPY --from=build /out/rattle /usr/local/bin/rattle
COPY --from=build /out/web /usr/share/rattle/web
COPY --from=web /web/vendor /usr/share/rattle/web/vendor

ENV RATTLE_ADDR=0.0.0.0:8080 \
    RATTLE_DATA_DIR=/var/lib/rattle \
    RATTLE_DATABASE_URL=sqlite:///var/lib/rattle/rattle.db \
    RATTLE_WEB_DIR=/usr/share/rattle/web \
    RUST_LOG=info

USER rattle:rattle
WORKDIR /var/lib/rattle
VOLUME ["/var/lib/rattle"]
EXPOSE 8080
# SIGTERM (docker stop) shuts down gracefully: running jobs go back to the queue and are
# resumed by the next container on the same volume.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/healthz > /dev/null || exit 1

ENTRYPOINT ["/usr/local/bin/rattle"]
CMD ["serve"]
