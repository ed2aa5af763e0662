# Kubernetes Indexed Job: one shard of a forest's trees per completion index (docs/distributed.md
# "Forests"). Image and volume as for k8s-generate-job.yaml; the training corpus must be on the
# volume (e.g. the merged output of that job):
#   kubectl apply -f scripts/distributed/k8s-train-job.yaml
#   kubectl wait --for=condition=complete job/handforge-train --timeout=24h
#   then run scripts/distributed/merge-model.sh /out/lrf 4 in a pod with the volume mounted, as the
#   merge step of k8s-generate-job.yaml does.
# completions must equal SHARD_COUNT. Failed pods are retried (backoffLimitPerIndex); a retry of a
# finished index finds its shard and does nothing.
apiVersion: batch/v1
kind: Job
metadata:
  name: handforge-train
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: train
          image: registry.example.org/handforge:0.1
          command: ["/opt/handforge/scripts/distributed/train-task.sh", "/out/lrf",
                    "--kind", "lrf", "--data", "/out/corpus/dataset", "--depth", "noisy", "--trees", "16",
                    "--threads", "2", "--quiet"]
          env:
            - name: SHARD_COUNT
              value: "4"
            - name: HANDFORGE
              value: /opt/handforge/build/release/handforge
          resources:
            requests: {cpu: "2", memory: 8Gi}
            limits: {cpu: "2", memory: 12Gi}
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: handforge-out
