# Scale on CPU: the work is CPU-bound computation (one worker per core, --workers).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: evasion
  labels:
    app.kubernetes.io/name: evasion
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: evasion
  minReplicas: 3
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
