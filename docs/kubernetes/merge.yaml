# The merge step of docs/kubernetes/trials.yaml: every shard file on the shared volume
# combined into /data/summary.json and /data/trials.jsonl (all lines in seed order). Apply it
# once the shards' Job has completed; it lists missing seeds and fails when any is missing.
apiVersion: batch/v1
kind: Job
metadata:
  name: cordon-trials-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: IMAGE
          command: ["/bin/sh", "-c"]
          args:
            - >-
              rm -f /data/trials.jsonl &&
              cordon trials merge --json --out /data/trials.jsonl /data/shard-*.jsonl
              > /data/summary.json; s=$?; cat /data/summary.json; exit $s
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: cordon-trials}
