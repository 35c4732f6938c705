arm: {enabled: true}
