# openapi-python-client settings for scripts/contract_check.sh.
# The generator knows only JSON, octet-stream and text/* bodies; the SVG pictures
# (image/svg+xml, an XML text format) are read as text rather than dropped, and
# Arrow IPC streams (POST /envelopes, GET /map) are bytes (a `File` body).
content_type_overrides:
  image/svg+xml: text/plain
  application/vnd.apache.arrow.stream: application/octet-stream
# No formatting of the generated code (the default runs ruff, which is not
# installed): every remaining generator warning fails the check.
post_hooks: []
