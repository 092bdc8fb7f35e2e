# A cordon trials experiment as a Kubernetes Indexed Job: 100 shards of a 10,000-trial run of
# the `paper` scenario, 10 pods at a time, each writing its shard file to a shared volume.
# merge.yaml beside this file combines them. docs/trials.md, "Kubernetes", explains it. The
# project has no cluster on its machines: this manifest is not run by it.
#
#   kubectl apply -f docs/kubernetes/trials.yaml
#   kubectl wait --for=condition=complete job/cordon-trials --timeout=24h
#   kubectl apply -f docs/kubernetes/merge.yaml
#   kubectl logs job/cordon-trials-merge            # the merged summary (JSON)
#
# IMAGE is any image with the `cordon` binary on PATH (for example a Debian image with
# target/release/cordon copied to /usr/local/bin).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: cordon-trials
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cordon-trials
spec:
  completionMode: Indexed
  completions: 100        # N shards: shard I of N is the pod with JOB_COMPLETION_INDEX=I
  parallelism: 10         # pods at once
  backoffLimitPerIndex: 3 # a failed shard is retried and resumes from its file
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: IMAGE
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {cpu: "2", memory: 1Gi}
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec cordon trials paper --runs 10000 --seed-start 1
              --shard "$JOB_COMPLETION_INDEX/100" --jobs 2 --progress lines
              --out "/data/shard-$JOB_COMPLETION_INDEX.jsonl" --json
              > "/data/shard-$JOB_COMPLETION_INDEX.summary.json"
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: cordon-trials}
