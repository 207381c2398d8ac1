# The service's settings (each flag has a SPRING_* twin; see `swinging-spring --help`).
apiVersion: v1
kind: ConfigMap
metadata:
  name: swinging-spring
data:
  SPRING_BIND: "0.0.0.0:8080"
  SPRING_LOG_FORMAT: "json"
  SPRING_LOG: "info"
  # One pod has up to 2 CPUs (limits below): a few solves at once, a short queue,
  # then 503 overloaded with Retry-After so the load balancer and the autoscaler react.
  SPRING_MAX_CONCURRENT_SOLVES: "4"
  SPRING_MAX_QUEUED_SOLVES: "32"
  SPRING_REQUEST_TIMEOUT_MS: "10000"
  # Must stay below terminationGracePeriodSeconds (30 s) minus the preStop pause (5 s).
  SPRING_SHUTDOWN_GRACE_MS: "20000"
