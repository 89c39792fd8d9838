# HTTP/JSON (and gRPC for clients that do not balance themselves) through kube-proxy.
# Note: kube-proxy balances connections, not calls; a long-lived gRPC channel sticks to one
# pod. gRPC clients that can, use the headless Service (service-headless.yaml).
apiVersion: v1
kind: Service
metadata:
  name: evasion
  labels:
    app.kubernetes.io/name: evasion
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: server
  ports:
    - name: http
      port: 8080
      targetPort: http
      protocol: TCP
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
