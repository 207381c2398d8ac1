# syntax=docker/dockerfile:1
# The swinging-spring service: a statically linked binary in an empty image.
#
#   docker build -t swinging-spring \
#     --build-arg SPRING_GIT_COMMIT="$(git rev-parse HEAD)" \
#     --build-arg SPRING_GIT_DIRTY="$(git diff --quiet HEAD && echo false || echo true)" \
#     --build-arg SOURCE_URL=<the repository's URL> .
#   docker run --rm -p 8080:8080 swinging-spring
#
# The build context has no .git: the commit and the tree's state come in as
# build arguments, for `--version`, the build_info gauge and the image's
# labels (empty: the binary says `unknown`).

# ---- build: dependencies in their own layer, rebuilt only when the manifests change
FROM rust:1.95-bookworm AS builder
WORKDIR /src
ENV RUSTFLAGS="-C target-feature=+crt-static" \
    CARGO_TERM_COLOR=never
# The crate list embedded in the binary, for scanners (scripts/build_static.sh).
RUN cargo install --locked cargo-auditable --version 0.7.7
COPY Cargo.toml Cargo.lock build.rs ./
RUN mkdir -p src benches \
    && echo 'fn main() {}' > src/main.rs \
    && touch src/lib.rs \
    && for bench in solver elliptic trajectory scaling; do echo 'fn main() {}' > "benches/${bench}.rs"; done \
    && cargo auditable build --release --locked --target x86_64-unknown-linux-gnu \
    && rm -rf src benches
COPY src ./src
COPY benches ./benches
ARG SPRING_GIT_COMMIT=""
ARG SPRING_GIT_DIRTY=""
RUN touch src/main.rs src/lib.rs \
    && cargo auditable build --release --locked --target x86_64-unknown-linux-gnu \
    && cp target/x86_64-unknown-linux-gnu/release/swinging-spring /swinging-spring

# ---- run: nothing but the binary, as an unprivileged user
FROM scratch
ARG SPRING_GIT_COMMIT=""
ARG SOURCE_URL=""
# OCI labels; version and licence as Cargo.toml says (scripts/deploy_check.sh
# compares).
LABEL org.opencontainers.image.title="swinging-spring" \
      org.opencontainers.image.description="Reference HTTP service for the resonant swinging spring (Lynch & Houghton)" \
      org.opencontainers.image.version="0.1.0" \
      org.opencontainers.image.licenses="MIT" \
      org.opencontainers.image.revision="${SPRING_GIT_COMMIT}" \
      org.opencontainers.image.source="${SOURCE_URL}"
COPY --from=builder /swinging-spring /swinging-spring
USER 65532:65532
ENV SPRING_BIND=0.0.0.0:8080 \
    SPRING_LOG_FORMAT=json
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=2s --retries=3 \
    CMD ["/swinging-spring", "healthcheck"]
ENTRYPOINT ["/swinging-spring"]
