# evasion-server: gRPC :50051, HTTP/JSON :8080, Prometheus /metrics :9464.
# - Probes: native gRPC (grpc.health.v1) for liveness (service "") and readiness (service
#   evasion.v1.EvasionService, NOT_SERVING while draining), so a stopping pod leaves the
#   Service endpoints before its listeners close.
# - Shutdown: SIGTERM -> the server drains for --drain-seconds (ConfigMap DRAIN_SECONDS=10);
#   the preStop sleep (5 s) lets endpoint removal reach kube-proxy and clients first;
#   terminationGracePeriodSeconds 30 > 5 + 10 + ~1 s to close the metrics listener.
# - File descriptors: the server needs one per connection (HTTP keep-alive, gRPC) plus a
#   few dozen of its own; the edge work sizes it at a few thousand per server. Kubernetes has
#   no per-pod rlimit field: the container inherits the runtime's default (containerd and
#   CRI-O: 1048576 soft/hard on current distributions; docs/deploy.md says how to check).
# - Security: non-root uid 10001 (the image's user), read-only root filesystem (the server
#   writes nothing; /tmp is an emptyDir), no privilege escalation, every capability dropped.
# - TLS and tokens: the Secret evasion-tls is mounted at /etc/evasion/tls (optional: the
#   pod starts without it). The server flags --tls-cert/--tls-key/--tls-client-ca/
#   --auth-token-file come with the security work; uncomment them below when they are in.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: evasion
  labels:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: server
spec:
  replicas: 3
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: evasion
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: evasion
        app.kubernetes.io/component: server
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: evasion
              app.kubernetes.io/component: server
      containers:
        - name: server
          image: evasion
          imagePullPolicy: IfNotPresent
          args:
            - --grpc-port=50051
            - --http-port=8080
            - --metrics-port=9464
            - --drain-seconds=$(DRAIN_SECONDS)
            - --workers=$(WORKERS)
            - --log-format=$(LOG_FORMAT)
            - --log-level=$(LOG_LEVEL)
            - --max-message-bytes=$(MAX_MESSAGE_BYTES)
            - --max-deadline-ms=$(MAX_DEADLINE_MS)
            - --http-deadline-ms=$(HTTP_DEADLINE_MS)
            # With the security work's flags (optional Secret evasion-tls below):
            # - --tls-cert=/etc/evasion/tls/tls.crt
            # - --tls-key=/etc/evasion/tls/tls.key
            # - --tls-client-ca=/etc/evasion/tls/ca.crt
            # - --auth-token-file=/etc/evasion/tls/tokens
          envFrom:
            - configMapRef:
                name: evasion-flags
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: http
              containerPort: 8080
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
              service: evasion.v1.EvasionService
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 1
            successThreshold: 1
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          securityContext:
            runAsNonRoot: true
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            privileged: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
            - name: tls
              mountPath: /etc/evasion/tls
              readOnly: true
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
        - name: tls
          secret:
            secretName: evasion-tls
            optional: true
            defaultMode: 0440
