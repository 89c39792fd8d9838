# The server's flags (docs/service.md), read by the Deployment as environment variables and
# passed on its command line. --drain-seconds must stay below the Deployment's
# terminationGracePeriodSeconds (30): 10 s drain + the preStop 5 s + about 1 s to close.
apiVersion: v1
kind: ConfigMap
metadata:
  name: evasion-flags
  labels:
    app.kubernetes.io/name: evasion
data:
  DRAIN_SECONDS: "10"
  WORKERS: "2"
  LOG_FORMAT: json
  LOG_LEVEL: info
  MAX_MESSAGE_BYTES: "4194304"
  MAX_DEADLINE_MS: "600000"
  HTTP_DEADLINE_MS: "30000"
