# The service's settings (each flag has a SPRING_* twin; see `swinging-spring --help`).
apiVersion: v1
kind: ConfigMap
metadata:
  name: swinging-spring
data:
  SPRING_BIND: "0.0.0.0:8080"
  SPRING_LOG_FORMAT: "json"
  SPRING_LOG: "info"
  # One pod has up to 2 CPUs (limits below): a few solves at once, and a queue
  # deep enough that ordinary traffic on 64 connections is not shed (0 % 503 in
  # tests/process/memory_limit.rs; 32 shed 12 %); past it 503 overloaded with
  # Retry-After so the load balancer and the autoscaler react.
  SPRING_MAX_CONCURRENT_SOLVES: "4"
  SPRING_MAX_QUEUED_SOLVES: "256"
  SPRING_REQUEST_TIMEOUT_MS: "10000"
  # The working memory of the requests in flight: "auto" derives it from the
  # container's memory limit (resources.limits.memory of the Deployment, read
  # from the cgroup at start): the limit less the memory at rest, the
  # connections' share and the allocator's: 120 MiB of the 256Mi with 512
  # connections (SECURITY.md, "Memory"). Past it, 503 overloaded at once.
  SPRING_RESPONSE_BUDGET_BYTES: "auto"
  # POST /envelopes: a million states a request, bodies up to 48 MiB (a million
  # states as Arrow take 24 MB), the body reserved in the memory budget as it
  # arrives, then its decoding and its answer (SECURITY.md, "Memory").
  SPRING_MAX_BATCH_STATES: "1000000"
  SPRING_BATCH_BODY_LIMIT: "50331648"
  # After SIGTERM: /readyz answers 503 draining while the pod serves on for the
  # delay (3 s), then the listener closes and in-flight requests drain for the
  # grace (20 s). preStop pause (5 s) + delay + grace = 28 s, inside
  # terminationGracePeriodSeconds (30 s) with 2 s to spare.
  SPRING_SHUTDOWN_DELAY_MS: "3000"
  SPRING_SHUTDOWN_GRACE_MS: "20000"
  # Slow or idle clients: a request head must be complete within 5 s, a
  # kept-alive connection idle for 60 s is closed (a proxy in front that keeps
  # idle backend connections longer must retry or be set below this).
  SPRING_HEADER_READ_TIMEOUT_MS: "5000"
  SPRING_IDLE_TIMEOUT_MS: "60000"
  # A client that reads none of a response for 30 s is cut, so stalled readers
  # cannot hold the response budget.
  SPRING_WRITE_TIMEOUT_MS: "30000"
  # Open connections; at the cap a new one takes the place of the one idle
  # longest, else a probe place (/healthz, /readyz), else a fast 503
  # overloaded. Each holds up to 128 KiB of the memory limit (a request that
  # reserves nothing, and its body), which the budget sets aside.
  SPRING_MAX_CONNECTIONS: "512"
