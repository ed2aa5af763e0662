# Kubernetes Indexed Job: one shard of a generation run per completion index (docs/distributed.md).
# Build the image from this checkout (scripts/distributed/Dockerfile), push it where the cluster
# pulls from, set `image:` below, and give the pods a ReadWriteMany volume for the output:
#   docker build -f scripts/distributed/Dockerfile -t registry.example.org/handforge:0.1 .
#   kubectl apply -f scripts/distributed/k8s-generate-job.yaml
#   kubectl wait --for=condition=complete job/handforge-generate --timeout=24h
#   kubectl run handforge-merge --rm -i --restart=Never --image=registry.example.org/handforge:0.1 \
#     --overrides='{"spec":{"volumes":[{"name":"out","persistentVolumeClaim":{"claimName":"handforge-out"}}],
#       "containers":[{"name":"m","image":"registry.example.org/handforge:0.1","volumeMounts":[{"name":"out","mountPath":"/out"}],
#       "command":["/opt/handforge/scripts/distributed/merge.sh","/out/corpus","64"]}]}}'
# completions must equal SHARD_COUNT. Failed pods are retried (backoffLimitPerIndex) and resume.
apiVersion: batch/v1
kind: Job
metadata:
  name: handforge-generate
spec:
  completionMode: Indexed
  completions: 64
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: generate
          image: registry.example.org/handforge:0.1
          command: ["/opt/handforge/scripts/distributed/shard-task.sh",
                    "/opt/handforge/assets/configs/thesis-str.json", "/out/corpus", "--threads", "2"]
          env:
            - name: SHARD_COUNT
              value: "64"
            - name: HANDFORGE
              value: /opt/handforge/build/release/handforge
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: handforge-out
