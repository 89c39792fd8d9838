# A Monte Carlo sweep as a Kubernetes Indexed Job (docs/experiments.md): shard i of N runs
#   evasion experiment sims ... --shard i/N      (i = the pod's completion index)
# and writes sims.shard-i-of-N.csv to the shared volume; the merge Job then writes
# sims.csv, sims.svg and sims_ratio.svg, byte for byte what one unsharded run writes.
#   kubectl apply -f deploy/k8s/experiment-job.yaml      # volume + sweep + merge
#   kubectl wait --for=condition=complete job/evasion-sims-merge --timeout=2h
# The merge Job waits (bounded) until all N shard files are there, so both Jobs can be
# applied at once. Every argument of the sweep must be the same in both Jobs' SWEEP.
# Layout here: 10^6 trials = 15 values of n (2..30 step 2) x 66 667 trials, in 100 shards
# of ~10 000 trials each, 20 pods at a time.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: evasion-experiments
  labels:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: experiment
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 2Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: evasion-sims
  labels:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: experiment
spec:
  completionMode: Indexed
  completions: 100
  parallelism: 20
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: evasion
        app.kubernetes.io/component: experiment
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: shard
          image: evasion
          command: ["evasion"]
          args:
            - experiment
            - sims
            - --trials=66667
            - --n-min=2
            - --n-max=30
            - --n-step=2
            - --seed=1
            - --shard=$(JOB_COMPLETION_INDEX)/100
            - --out-dir=/data/sims/shards
          env:
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "1"
              memory: 512Mi
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: evasion-experiments
---
apiVersion: batch/v1
kind: Job
metadata:
  name: evasion-sims-merge
  labels:
    app.kubernetes.io/name: evasion
    app.kubernetes.io/component: experiment
spec:
  backoffLimit: 2
  # Bounded: the shards are expected within the deadline (docs/experiments.md's timing).
  activeDeadlineSeconds: 14400
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: evasion
        app.kubernetes.io/component: experiment
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: merge
          image: evasion
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              dir=/data/sims/shards
              until [ "$(ls "$dir" 2>/dev/null | grep -c '^sims\.shard-[0-9]*-of-100\.csv$')" = 100 ]; do
                sleep 30
              done
              exec evasion experiment merge --out-dir /data/sims "$dir"/sims.shard-*-of-100.csv
          resources:
            requests:
              cpu: 500m
              memory: 512Mi
            limits:
              cpu: "1"
              memory: 2Gi
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: evasion-experiments
