<rayman>
  <system>
    <resolution width="320"
                height="20000"/>
  </system>
</rayman>
