<rayman>
  <system>
    <resolution width="320.5" height="240"/>
  </system>
</rayman>
