# evasion-server behind a HAProxy sidecar per pod (the hardened front, container "front":
# docs/security.md, "What the bare server does not defend"): the front owns the pod's gRPC
# :50051 and HTTP/JSON :8080; the server listens on 127.0.0.1:50061 and :8081 only (not
# reachable from outside the pod); Prometheus /metrics :9464 stays on the pod's address.
# The front's haproxy.cfg is deploy/lb/haproxy.cfg rendered (front-configmap.yaml).
# - Probes: the server's with `evasion health` (exec) on its loopback port: liveness on
#   service "", readiness on evasion.v1.EvasionService (NOT_SERVING while draining), so a
#   stopping pod leaves the Service endpoints before its listeners close; the front's
#   readiness is a native gRPC probe through it, its liveness HAProxy's /lb-healthz.
# - Shutdown: SIGTERM -> the server drains for --drain-seconds (ConfigMap DRAIN_SECONDS=10);
#   the preStop sleep (5 s) lets endpoint removal reach kube-proxy and clients first;
#   terminationGracePeriodSeconds 30 > 5 + 10 + ~1 s to close the metrics listener. The
#   front's preStop sleeps 16 s (SIGTERM stops HAProxy at once), past the server's drain.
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
            # The API ports on the pod's loopback only: clients reach them through the
            # front (container "front" below); /metrics stays on the pod's address.
            - --bind-address=127.0.0.1
            - --metrics-bind-address=0.0.0.0
            - --grpc-port=50061
            - --http-port=8081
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
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Probes on the server's own loopback port (exec: the kubelet's gRPC probe would
          # dial the pod's address): liveness restarts the server, not the front, when the
          # server stops answering (with the listener self-check, also when its gRPC
          # listener stops accepting, issue 17 D12).
          startupProbe:
            exec:
              command: ["evasion", "health", "--server", "127.0.0.1:50061", "--timeout", "1"]
            periodSeconds: 1
            timeoutSeconds: 2
            failureThreshold: 30
          readinessProbe:
            exec:
              command: ["evasion", "health", "--server", "127.0.0.1:50061", "--timeout", "1",
                        "--service", "evasion.v1.EvasionService"]
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 1
            successThreshold: 1
          livenessProbe:
            exec:
              command: ["evasion", "health", "--server", "127.0.0.1:50061", "--timeout", "2"]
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
        # The hardened front (deploy/lb/haproxy.cfg rendered into front-configmap.yaml):
        # HTTP/2 terminated here, with per-connection stream and request-rate limits and a
        # cap on requests in flight to the server, for the attacks grpc 1.51 cannot defend
        # (docs/security.md, "What the bare server does not defend"). It owns the pod's API
        # ports; the Services and the NetworkPolicy name them (grpc, http).
        - name: front
          image: evasion-lb
          imagePullPolicy: IfNotPresent
          command: ["haproxy", "-W", "-db", "-f", "/etc/evasion-front/haproxy.cfg"]
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: http
              containerPort: 8080
              protocol: TCP
          # Ready when a health Check through the front reaches a serving server.
          readinessProbe:
            grpc:
              port: 50051
              service: evasion.v1.EvasionService
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 1
            successThreshold: 1
          livenessProbe:
            httpGet:
              path: /lb-healthz
              port: 8080
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          # SIGTERM stops HAProxy at once (calls in flight are cut): it waits for the
          # server's preStop (5 s) and drain (DRAIN_SECONDS=10) to end first.
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "16"]
          resources:
            requests:
              cpu: 100m
              memory: 64Mi
            limits:
              cpu: "1"
              memory: 256Mi
          securityContext:
            runAsNonRoot: true
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            privileged: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: front-config
              mountPath: /etc/evasion-front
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
        - name: front-config
          configMap:
            name: evasion-front
