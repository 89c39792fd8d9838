# Voluntary disruptions (node drains, upgrades) keep at least two pods serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: evasion
  labels:
    app.kubernetes.io/name: evasion
spec:
  minAvailable: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: evasion
      app.kubernetes.io/component: server
