# syntax=docker/dockerfile:1
# The swinging-spring service: a statically linked binary in an empty image.
#
#   docker build -t swinging-spring .
#   docker run --rm -p 8080:8080 swinging-spring

# ---- build: dependencies in their own layer, rebuilt only when the manifests change
FROM rust:1.95-bookworm AS builder
WORKDIR /src
ENV RUSTFLAGS="-C target-feature=+crt-static" \
    CARGO_TERM_COLOR=never
COPY Cargo.toml Cargo.lock ./
RUN mkdir -p src benches \
    && echo 'fn main() {}' > src/main.rs \
    && touch src/lib.rs \
    && for bench in solver elliptic trajectory scaling; do echo 'fn main() {}' > "benches/${bench}.rs"; done \
    && cargo build --release --locked --target x86_64-unknown-linux-gnu \
    && rm -rf src benches
COPY src ./src
COPY benches ./benches
RUN touch src/main.rs src/lib.rs \
    && cargo build --release --locked --target x86_64-unknown-linux-gnu \
    && cp target/x86_64-unknown-linux-gnu/release/swinging-spring /swinging-spring

# ---- run: nothing but the binary, as an unprivileged user
FROM scratch
COPY --from=builder /swinging-spring /swinging-spring
USER 65532:65532
ENV SPRING_BIND=0.0.0.0:8080 \
    SPRING_LOG_FORMAT=json
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=2s --retries=3 \
    CMD ["/swinging-spring", "healthcheck"]
ENTRYPOINT ["/swinging-spring"]
