# Ingress to the server pods: the API ports (gRPC, HTTP) from any pod in the namespace, or
# from pods labelled evasion-client=true in any namespace; /metrics only from pods labelled
# app.kubernetes.io/name=prometheus. The kubelet's probes are not subject to the policy.
# Egress: none needed (the server calls nothing), apart from DNS.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: evasion
  labels:
    app.kubernetes.io/name: evasion
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: evasion
      app.kubernetes.io/component: server
  policyTypes: [Ingress, Egress]
  ingress:
    - from:
        - podSelector: {}
        - namespaceSelector: {}
          podSelector:
            matchLabels:
              evasion-client: "true"
      ports:
        - port: grpc
          protocol: TCP
        - port: http
          protocol: TCP
    - from:
        - namespaceSelector: {}
          podSelector:
            matchLabels:
              app.kubernetes.io/name: prometheus
      ports:
        - port: metrics
          protocol: TCP
  egress:
    - ports:
        - port: 53
          protocol: UDP
        - port: 53
          protocol: TCP
