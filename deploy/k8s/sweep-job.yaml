# An xcheck campaign as a Kubernetes Indexed Job: pod K of N runs shard K/N into
# /data/shard-K on a shared volume; a second Job merges. Set the image (one holding the
# xcheck binary and the sweep file), the claim and N (completions = parallelism cap).
apiVersion: batch/v1
kind: Job
metadata:
  name: xcheck-sweep
spec:
  completionMode: Indexed
  completions: 16          # N shards
  parallelism: 8           # pods at once
  backoffLimitPerIndex: 2  # a failed shard is retried alone; it resumes its finished cases
  maxFailedIndexes: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/xcheck:latest
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { cpu: "2", memory: 2Gi }
          env:
            - name: SHARDS
              value: "16"    # must equal completions
          command: ["/bin/sh", "-c"]
          args:
            - |
              xcheck sweep /sweeps/campaign.toml --out /data/shard-$JOB_COMPLETION_INDEX \
                --shard $JOB_COMPLETION_INDEX/$SHARDS --threads 2
              code=$?
              # 1 is a finding in some case (written in the summary), not a failed shard;
              # 2 (bad input) and 3 (a case's run failed, or the campaign did) fail it.
              [ $code -le 1 ] && exit 0 || exit $code
          volumeMounts:
            - { name: data, mountPath: /data }
            - { name: sweeps, mountPath: /sweeps }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: xcheck-campaign }   # ReadWriteMany
        - name: sweeps
          configMap: { name: xcheck-sweep-file }                  # key campaign.toml
---
apiVersion: batch/v1
kind: Job
metadata:
  name: xcheck-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/xcheck:latest
          command: ["/bin/sh", "-c"]
          args:
            - |
              xcheck sweep merge /data/shard-* --out /data/merged
              code=$?
              [ $code -le 1 ] && exit 0 || exit $code
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: xcheck-campaign }
