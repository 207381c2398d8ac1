# Redocly lint configuration for scripts/contract_check.sh: the recommended rules,
# every error fatal.
extends:
  - recommended
rules:
  # Kept as a warning: /healthz and /readyz are probes that take no parameters and
  # no body, so there is no client error for them to answer (their only non-200 is
  # the 503 `draining` of /readyz). Every other operation must declare its 4XX.
  operation-4xx-response: warn
