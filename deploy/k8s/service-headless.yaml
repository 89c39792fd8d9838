# Client-side gRPC balancing: one A record per ready pod, e.g.
#   evasion --server dns:///evasion-grpc.NAMESPACE.svc.cluster.local:50051 --lb round_robin
# (round_robin over every pod, retries UNAVAILABLE on another). Pods that are not ready
# (starting, draining) are not published.
apiVersion: v1
kind: Service
metadata:
  name: evasion-grpc
  labels:
    app.kubernetes.io/name: evasion
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
